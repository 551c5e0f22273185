#include "runtime/phases.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "model/input_error.h"

namespace bipedgen::runtime {
namespace {

const char* SideName(model::Side s) { return s == model::Side::kLeft ? "left" : "right"; }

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
  for (std::size_t i = 0; i < n; ++i) {
    PhaseSample& s = p.samples[i];
    s.support = z_FL[i] <= z_FR[i] ? Side::kLeft : Side::kRight;
    const double ground = std::min(z_FL[i], z_FR[i]);
    s.contact_left = z_FL[i] - ground <= contact_travel;
    s.contact_right = z_FR[i] - ground <= contact_travel;
    if (i > 0 && s.support != p.samples[i - 1].support) support_changed = true;
  }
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
    p.windows.push_back(w);
    i = j;
  }
  if (p.windows.empty())
    throw InputError({.what = "no double support in the recording",
                      .where = "gait phases",
                      .expected = fmt::format("samples where both F points are within {:g} m of the ground",
                                              contact_travel),
                      .got = "never both feet in contact (running, or a foot never lands)",
                      .hint = "the paper's method balances walking: it needs double-support phases"});
  // The sway is locked to the steps: every foot must swing, and every double
  // support must hand the support to the other leg. A foot that stays within
  // the spring's travel, or touches down and lifts again under the same
  // standing leg, makes double supports that are not steps.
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
  for (const DoubleSupportWindow& w : p.windows) {
    const Side before = p.samples[w.first - 1].support;
    if (w.next != before) continue;
    const Side other = before == Side::kLeft ? Side::kRight : Side::kLeft;
    throw InputError(
        {.what = fmt::format("the {} foot touches down without taking the support over", SideName(other)),
         .where = fmt::format("gait phases, double support from {:.3f} to {:.3f} s", w.t_begin, w.t_end),
         .expected = "the other leg to support after each double support (a step)",
         .got = fmt::format("the {} leg supports before and after it", SideName(before)),
         .hint = "the swing foot comes within the spring's travel of the ground and lifts again: a stiff or frozen "
                 "knee that does not clear the ground, a stop, or a turn; the sway follows the steps"});
  }
  return p;
}

}  // namespace bipedgen::runtime
