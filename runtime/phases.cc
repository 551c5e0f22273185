#include <bipedgen/runtime/phases.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {
namespace {

const char* SideName(model::Side s) { return s == model::Side::kLeft ? "left" : "right"; }

// A foot's contacts from its heights above the standing foot: within the
// travel, where a crossing of it counts only if the foot goes
// kContactHysteresis past it before it crosses back. A gap that rises less
// than that above the travel is bridged, then a contact that dips less than
// that into it is dropped; runs at the recording's ends are kept as they are.
std::vector<bool> ContactsOf(std::span<const double> h, double travel) {
  const std::size_t n = h.size();
  std::vector<bool> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = h[i] <= travel;
  // Each maximal run of one state between runs of the other, if it goes less than the band beyond the travel, flipped.
  const auto flip_shallow = [&](bool state, auto shallow) {
    for (std::size_t i = 0; i < n;) {
      std::size_t j = i;
      while (j + 1 < n && c[j + 1] == c[i]) ++j;
      if (c[i] == state && i > 0 && j + 1 < n) {
        double extreme = h[i];
        for (std::size_t k = i; k <= j; ++k) extreme = state ? std::min(extreme, h[k]) : std::max(extreme, h[k]);
        if (shallow(extreme))
          for (std::size_t k = i; k <= j; ++k) c[k] = !state;
      }
      i = j + 1;
    }
  };
  flip_shallow(false, [&](double peak) { return peak <= travel + kContactHysteresis; });
  flip_shallow(true, [&](double low) { return low > travel - kContactHysteresis; });
  return c;
}

}  // namespace

using model::Side;

std::vector<SwayEvent> Phases::SwayEvents() const {
  std::vector<SwayEvent> events;
  for (const DoubleSupportWindow& w : windows) events.push_back({w.middle(), w.next});
  return events;
}

Phases DetectPhases(std::span<const double> t, std::span<const double> z_FL, std::span<const double> z_FR,
                    double contact_travel) {
  Phases p;
  const std::size_t n = t.size();
  if (z_FL.size() != n || z_FR.size() != n)
    throw InputError({.what = "height series of another length than the times",
                      .where = "gait phases",
                      .expected = fmt::format("{} heights of each F point, one per time", n),
                      .got = fmt::format("{} of F_L and {} of F_R", z_FL.size(), z_FR.size()),
                      .hint = "pass the heights at the sample times"});
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(z_FL[i]) || !std::isfinite(z_FR[i]))
      throw InputError({.what = "non-finite F height",
                        .where = fmt::format("gait phases, sample {}", i),
                        .expected = "finite heights of F_L and F_R in R [m]",
                        .got = fmt::format("z_FL = {}, z_FR = {}", z_FL[i], z_FR[i]),
                        .hint = "a NaN would count as the right foot standing"});
  p.samples.resize(n);
  bool support_changed = false;
  std::vector<double> hL(n), hR(n);
  for (std::size_t i = 0; i < n; ++i) {
    PhaseSample& s = p.samples[i];
    s.support = z_FL[i] <= z_FR[i] ? Side::kLeft : Side::kRight;
    const double ground = std::min(z_FL[i], z_FR[i]);
    hL[i] = z_FL[i] - ground;
    hR[i] = z_FR[i] - ground;
    if (i > 0 && s.support != p.samples[i - 1].support) support_changed = true;
  }
  const std::vector<bool> cL = ContactsOf(hL, contact_travel), cR = ContactsOf(hR, contact_travel);
  for (std::size_t i = 0; i < n; ++i) p.samples[i].contact_left = cL[i], p.samples[i].contact_right = cR[i];
  if (!support_changed)
    throw InputError({.what = "the support never changes between the legs",
                      .where = "gait phases",
                      .expected = "at least one step (z_FL <= z_FR on some samples, z_FL > z_FR on others)",
                      .got = fmt::format("the {} leg supports on all {} samples",
                                         SideName(p.samples.front().support), n),
                      .hint = "a recording of standing or of one leg only cannot be balanced by stepping"});
  // Complete windows: both feet in contact, single support before and after.
  for (std::size_t i = 1; i < n; ++i) {
    if (!p.samples[i].double_support() || p.samples[i - 1].double_support()) continue;
    std::size_t j = i;
    while (j + 1 < n && p.samples[j + 1].double_support()) ++j;
    if (j + 1 >= n) break;  // runs to the end of the recording: incomplete
    DoubleSupportWindow w;
    w.first = static_cast<int>(i);
    w.last = static_cast<int>(j);
    // The edges lie between samples: take the midpoints so the window's middle is unbiased.
    w.t_begin = 0.5 * (t[i - 1] + t[i]);
    w.t_end = 0.5 * (t[j] + t[j + 1]);
    w.next = p.samples[j + 1].support;
    const Side before = p.samples[i - 1].support;
    if (w.next == before)
      p.touches.push_back({before == Side::kLeft ? Side::kRight : Side::kLeft, w.first, w.last, t[i], t[j]});
    else
      p.windows.push_back(w);
    i = j;
  }
  if (p.windows.empty() && p.touches.empty())
    throw InputError({.what = "no double support in the recording",
                      .where = "gait phases",
                      .expected = fmt::format("samples where both F points are within {:g} m of the ground",
                                              contact_travel),
                      .got = "never both feet in contact (running, or a foot never lands)",
                      .hint = "the paper's method balances walking: it needs double-support phases"});
  // The sway is locked to the steps: every foot must swing. A foot that stays
  // within the spring's travel makes double supports that are not steps.
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const bool lifts = std::any_of(p.samples.begin(), p.samples.end(), [side](const PhaseSample& s) {
      return !(side == Side::kLeft ? s.contact_left : s.contact_right);
    });
    if (!lifts)
      throw InputError({.what = fmt::format("the {} foot never lifts", SideName(side)),
                        .where = "gait phases",
                        .expected = fmt::format("the {} F point more than {:g} m above the standing foot's in "
                                                "its swing",
                                                SideName(side), contact_travel),
                        .got = fmt::format("at most {:g} m above it on all {} samples", contact_travel, n),
                        .hint = "the method balances walking, where each foot swings in turn; a foot that shuffles "
                                "or a leg held straight does not step"});
  }
  if (p.windows.empty())
    throw InputError({.what = "no double support hands the support over",
                      .where = "gait phases",
                      .expected = "a double support with one leg supporting before it and the other after it (a step)",
                      .got = fmt::format("{} double supports, each under the same standing leg before and after",
                                         p.touches.size()),
                      .hint = "the swing foot comes within the spring's travel of the ground and lifts again: a stiff "
                              "or frozen knee that does not clear the ground, a stop, or a turn; the sway follows "
                              "the steps"});
  return p;
}

}  // namespace bipedgen::runtime
