#include <bipedgen/runtime/sway.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {

Sway Sway::Build(std::span<const SwayEvent> events) {
  if (events.size() < 2)
    throw InputError({.what = "too few double-support windows to lock the sway to",
                      .where = "gait phases",
                      .expected = "at least two complete double-support windows",
                      .got = fmt::format("{}", events.size()),
                      .hint = "the recording must hold at least one full step with double support at both ends"});
  Sway s;
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (k > 0 && !(events[k].time > events[k - 1].time))
      throw InputError({.what = "double-support windows out of order",
                        .where = fmt::format("gait phases, window {}", k + 1),
                        .expected = "increasing times",
                        .got = fmt::format("{} s after {} s", events[k].time, events[k - 1].time),
                        .hint = "this is a bug in the phase detection; please report it"});
    if (k > 0 && events[k].toward == events[k - 1].toward)
      throw InputError({.what = "the support does not alternate between the legs",
                        .where = fmt::format("gait phases, double support at {:.3f} s", events[k].time),
                        .expected = "the other leg to support next after each double support",
                        .got = fmt::format("the {} leg twice in a row",
                                           events[k].toward == model::Side::kLeft ? "left" : "right"),
                        .hint = "every double support DetectPhases accepts hands the support over; a support "
                                "change between two samples with no double support between them breaks the "
                                "alternation (a finer analysis, PlanOptions::oversample, may find it)"});
    s.times_.push_back(events[k].time);
  }
  s.sigma0_ = model::SideSign(events.front().toward);
  std::vector<double> phi(events.size());
  for (std::size_t k = 0; k < phi.size(); ++k) phi[k] = std::numbers::pi * static_cast<double>(k);
  s.phase_ = s.Fit(phi);
  return s;
}

// Natural cubic spline: tridiagonal system for the second derivatives (Thomas algorithm).
Sway::Cubic Sway::Fit(std::span<const double> y) const {
  const std::size_t n = times_.size();
  Cubic c{{y.begin(), y.end()}, std::vector<double>(n, 0.0)};
  if (n < 3) return c;
  std::vector<double> diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = times_[i] - times_[i - 1], h1 = times_[i + 1] - times_[i];
    diag[i] = (h0 + h1) / 3.0;
    upper[i] = h1 / 6.0;
    rhs[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
  }
  // Forward elimination over the interior unknowns 1..n-2 (lower = previous upper).
  for (std::size_t i = 2; i + 1 < n; ++i) {
    const double lower = (times_[i] - times_[i - 1]) / 6.0;
    const double w = lower / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    c.m[i] = (rhs[i] - (i + 2 < n ? upper[i] * c.m[i + 1] : 0.0)) / diag[i];
    if (i == 1) break;
  }
  return c;
}

void Sway::Eval(const Cubic& c, double t, double& v, double& vd, double& vdd) const noexcept {
  const std::size_t n = times_.size();
  // Outside the events: continue linearly (natural ends have zero curvature).
  if (t <= times_.front() || t >= times_.back()) {
    const bool left = t <= times_.front();
    const std::size_t i = left ? 0 : n - 2;
    const double h = times_[i + 1] - times_[i];
    const double slope = (c.y[i + 1] - c.y[i]) / h + (left ? -(2.0 * c.m[i] + c.m[i + 1]) : (c.m[i] + 2.0 * c.m[i + 1])) * h / 6.0;
    const double t_end = left ? times_.front() : times_.back();
    const double y_end = left ? c.y.front() : c.y.back();
    v = y_end + slope * (t - t_end);
    vd = slope;
    vdd = 0.0;
    return;
  }
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  const double h = times_[i + 1] - times_[i];
  const double a = (times_[i + 1] - t) / h, b = (t - times_[i]) / h;
  v = a * c.y[i] + b * c.y[i + 1] + ((a * a * a - a) * c.m[i] + (b * b * b - b) * c.m[i + 1]) * h * h / 6.0;
  vd = (c.y[i + 1] - c.y[i]) / h + ((1.0 - 3.0 * a * a) * c.m[i] + (3.0 * b * b - 1.0) * c.m[i + 1]) * h / 6.0;
  vdd = a * c.m[i] + b * c.m[i + 1];
}

std::pair<int, int> Sway::AmplitudesAt(double t, std::size_t n_amplitudes) const noexcept {
  if (n_amplitudes == 1) return {0, 0};
  const int n = static_cast<int>(times_.size());
  if (t <= times_.front()) return {0, 0};
  if (t >= times_.back()) return {n - 1, n - 1};
  const int i = static_cast<int>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  return {i, i + 1};
}

void Sway::Weight(int k, double t, double& w, double& wd, double& wdd) const noexcept {
  w = wd = wdd = 0.0;
  const int n = static_cast<int>(times_.size());
  if ((k == 0 && t <= times_.front()) || (k == n - 1 && t >= times_.back())) {
    w = 1.0;  // constant beyond the first and last events
    return;
  }
  // Rising from event k-1 to k, falling from k to k+1: the smoothstep
  // s(u) = 10u^3 - 15u^4 + 6u^5 and 1 - s(u).
  const auto blend = [&](int a, bool rising) {
    const double h = times_[a + 1] - times_[a], u = (t - times_[a]) / h;
    const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    const double sd = 30.0 * u * u * (1.0 - u) * (1.0 - u) / h;
    const double sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (h * h);
    w = rising ? s : 1.0 - s;
    wd = rising ? sd : -sd;
    wdd = rising ? sdd : -sdd;
  };
  if (k > 0 && t > times_[k - 1] && t <= times_[k]) blend(k - 1, true);
  else if (k + 1 < n && t > times_[k] && t < times_[k + 1]) blend(k, false);
}

Sway::Amplitude Sway::AmplitudeAt(double t, const SwayParameters& p) const noexcept {
  Amplitude a;
  if (p.amplitude.size() == 1) {
    a.a = p.amplitude[0];
    return a;
  }
  const auto [k0, k1] = AmplitudesAt(t, p.amplitude.size());
  for (int k = k0; k <= k1; ++k) {
    double w, wd, wdd;
    Weight(k, t, w, wd, wdd);
    a.a += p.amplitude[k] * w;
    a.ad += p.amplitude[k] * wd;
    a.add += p.amplitude[k] * wdd;
  }
  return a;
}

namespace {

// th2 = -sigma0 A cos(psi), psi = phi - delta, and its first two time derivatives.
SwayValue Compose(double sigma0, double A, double Ad, double Add, double c, double s, double phid, double phidd) {
  SwayValue v;
  v.q = -sigma0 * A * c;
  v.qd = -sigma0 * (Ad * c - A * s * phid);
  v.qdd = -sigma0 * (Add * c - 2.0 * Ad * s * phid - A * c * phid * phid - A * s * phidd);
  return v;
}

}  // namespace

SwayValue Sway::Evaluate(double t, const SwayParameters& p) const noexcept {
  double phi, phid, phidd;
  Eval(phase_, t, phi, phid, phidd);
  const Amplitude a = AmplitudeAt(t, p);
  const double psi = phi - p.phase;
  return Compose(sigma0_, a.a, a.ad, a.add, std::cos(psi), std::sin(psi), phid, phidd);
}

SwayValue Sway::Derivative(double t, const SwayParameters& p, int parameter) const noexcept {
  double phi, phid, phidd;
  Eval(phase_, t, phi, phid, phidd);
  const double psi = phi - p.phase;
  const double c = std::cos(psi), s = std::sin(psi);
  const int n_amp = static_cast<int>(p.amplitude.size());
  if (parameter < n_amp) {
    // th2 is linear in each amplitude: replace A(t) by its basis function.
    if (n_amp == 1) return Compose(sigma0_, 1.0, 0.0, 0.0, c, s, phid, phidd);
    double w, wd, wdd;
    Weight(parameter, t, w, wd, wdd);
    return Compose(sigma0_, w, wd, wdd, c, s, phid, phidd);
  }
  // d/d delta: cos(psi) -> sin(psi), sin(psi) -> -cos(psi).
  const Amplitude a = AmplitudeAt(t, p);
  return Compose(sigma0_, a.a, a.ad, a.add, s, -c, phid, phidd);
}

}  // namespace bipedgen::runtime
