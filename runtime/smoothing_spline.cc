#include <bipedgen/runtime/smoothing_spline.h>

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {
namespace {

// Below 4 knots a natural spline has at most one interior curvature: the fit
// is then a line or a single bend, never a smoothing of a recording.
constexpr int kMinPoints = 4;

// Bisection bracket of FitToResidual, relative to the mean knot spacing h and
// the span T. The smoother damps a sinusoid of frequency w by about
// 1 / (1 + lambda * h * w^4): at 1e-6 h^3 even the Nyquist frequency passes
// (damping 1e-4), at 1e12 T^4 / h the cut-off is far below one period per span,
// which is the straight line to ~1e-12.
constexpr double kLowLambdaPerH3 = 1e-6;
constexpr double kHighLambdaPerT4OverH = 1e12;
// Residual is ~linear in lambda near 0; each widening step lowers it 1e6 times.
constexpr double kLowWidening = 1e6;
constexpr int kMaxLowWidenings = 10;
constexpr int kMaxBisections = 60;
constexpr double kResidualRelTol = 1e-10;

[[noreturn]] void Fail(std::string what, std::string where, std::string expected, std::string got,
                       std::string hint) {
  throw InputError({.what = std::move(what),
                    .where = std::move(where),
                    .expected = std::move(expected),
                    .got = std::move(got),
                    .hint = std::move(hint)});
}

void ValidatePoints(std::span<const double> t, std::span<const double> y, const char* entry) {
  if (t.size() != y.size()) {
    Fail("time and value counts differ", entry, fmt::format("{} values, one per time", t.size()),
         fmt::format("{} values", y.size()), "pass the times and the values of the same samples");
  }
  if (t.size() < static_cast<std::size_t>(kMinPoints)) {
    Fail("too few points for a cubic smoothing spline", entry,
         fmt::format("at least {} points", kMinPoints), fmt::format("{} points", t.size()),
         "a natural cubic spline through fewer points is at most a single bend; use a longer "
         "recording");
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i])) {
      Fail("non-finite sample", fmt::format("{}, sample {}", entry, i), "finite t and y",
           fmt::format("t = {}, y = {}", t[i], y[i]), "remove or repair the sample");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      Fail("time not strictly increasing", fmt::format("{}, sample {}", entry, i),
           fmt::format("t > {}", t[i - 1]), fmt::format("t = {}", t[i]),
           "sort the samples by time and drop repeated times");
    }
  }
}

// Coefficients of column j of Q (Green & Silverman's n x (n-2) second-difference
// matrix): rows j, j+1, j+2 of interior knot j+1.
struct QColumn {
  double a, b, c;
};

QColumn ColumnOf(const Eigen::VectorXd& h, int j) {
  return {1.0 / h[j], -1.0 / h[j] - 1.0 / h[j + 1], 1.0 / h[j + 1]};
}

}  // namespace

SmoothingSpline SmoothingSpline::Fit(std::span<const double> t, std::span<const double> y,
                                     double lambda) {
  ValidatePoints(t, y, "SmoothingSpline::Fit");
  if (!std::isfinite(lambda) || lambda < 0.0) {
    Fail("invalid smoothing parameter", "SmoothingSpline::Fit", "lambda >= 0 and finite",
         fmt::format("lambda = {}", lambda), "lambda = 0 interpolates; larger values smooth more");
  }
  const int n = static_cast<int>(t.size());
  const int m = n - 2;  // interior knots: the unknown curvatures
  Eigen::VectorXd h(n - 1);
  for (int k = 0; k + 1 < n; ++k) h[k] = t[k + 1] - t[k];

  // (R + lambda Q^T Q) gamma = Q^T y, symmetric positive definite with bandwidth 2:
  // d0 the diagonal, d1 and d2 the first and second superdiagonals.
  Eigen::VectorXd d0(m), d1 = Eigen::VectorXd::Zero(m), d2 = Eigen::VectorXd::Zero(m), rhs(m);
  for (int j = 0; j < m; ++j) {
    const QColumn q = ColumnOf(h, j);
    d0[j] = (h[j] + h[j + 1]) / 3.0 + lambda * (q.a * q.a + q.b * q.b + q.c * q.c);
    if (j + 1 < m) {
      const QColumn q1 = ColumnOf(h, j + 1);
      d1[j] = h[j + 1] / 6.0 + lambda * (q.b * q1.a + q.c * q1.b);
    }
    if (j + 2 < m) d2[j] = lambda * q.c * ColumnOf(h, j + 2).a;
    rhs[j] = q.a * y[j] + q.b * y[j + 1] + q.c * y[j + 2];
  }

  // Banded LDL^T, O(n). l1[i] = L(i, i-1), l2[i] = L(i, i-2). No pivoting is needed:
  // the matrix is positive definite (R is, Q^T Q is semidefinite).
  Eigen::VectorXd diag(m), l1 = Eigen::VectorXd::Zero(m), l2 = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    double di = d0[i];
    if (i >= 1) di -= l1[i] * l1[i] * diag[i - 1];
    if (i >= 2) di -= l2[i] * l2[i] * diag[i - 2];
    diag[i] = di;
    if (i + 1 < m) {
      double off = d1[i];
      if (i >= 1) off -= l2[i + 1] * l1[i] * diag[i - 1];
      l1[i + 1] = off / di;
    }
    if (i + 2 < m) l2[i + 2] = d2[i] / di;
  }
  Eigen::VectorXd g(m);
  for (int i = 0; i < m; ++i) {
    double z = rhs[i];
    if (i >= 1) z -= l1[i] * g[i - 1];
    if (i >= 2) z -= l2[i] * g[i - 2];
    g[i] = z;
  }
  for (int i = 0; i < m; ++i) g[i] /= diag[i];
  for (int i = m - 1; i >= 0; --i) {
    if (i + 1 < m) g[i] -= l1[i + 1] * g[i + 1];
    if (i + 2 < m) g[i] -= l2[i + 2] * g[i + 2];
  }

  // f = y - lambda Q gamma; with lambda = 0 f is y bit for bit.
  Eigen::VectorXd residual = Eigen::VectorXd::Zero(n);
  if (lambda > 0.0) {
    for (int j = 0; j < m; ++j) {
      const QColumn q = ColumnOf(h, j);
      residual[j] += lambda * q.a * g[j];
      residual[j + 1] += lambda * q.b * g[j];
      residual[j + 2] += lambda * q.c * g[j];
    }
  }

  SmoothingSpline s;
  s.lambda_ = lambda;
  s.t_.assign(t.begin(), t.end());
  s.f_.resize(n);
  s.gamma_.assign(n, 0.0);
  for (int k = 0; k < n; ++k) s.f_[k] = y[k] - residual[k];
  for (int j = 0; j < m; ++j) s.gamma_[j + 1] = g[j];
  s.max_abs_residual_ = residual.cwiseAbs().maxCoeff();
  s.rms_residual_ = std::sqrt(residual.squaredNorm() / n);
  return s;
}

SmoothingSpline SmoothingSpline::FitToResidual(std::span<const double> t, std::span<const double> y,
                                               double target_rms) {
  ValidatePoints(t, y, "SmoothingSpline::FitToResidual");
  if (!std::isfinite(target_rms) || target_rms < 0.0) {
    Fail("invalid residual target", "SmoothingSpline::FitToResidual", "target_rms >= 0 and finite",
         fmt::format("target_rms = {}", target_rms),
         "target_rms = 0 interpolates; use about the noise level of the data");
  }
  if (target_rms == 0.0) return Fit(t, y, 0.0);

  const double span = t.back() - t.front();
  const double h = span / static_cast<double>(t.size() - 1);
  double log_lo = std::log(kLowLambdaPerH3 * h * h * h);
  double log_hi = std::log(kHighLambdaPerT4OverH * span * span * span * span / h);

  SmoothingSpline hi = Fit(t, y, std::exp(log_hi));
  if (hi.rms_residual() <= target_rms) return hi;  // the line itself is close enough
  SmoothingSpline lo = Fit(t, y, std::exp(log_lo));
  for (int k = 0; k < kMaxLowWidenings && lo.rms_residual() > target_rms; ++k) {
    log_lo -= std::log(kLowWidening);
    lo = Fit(t, y, std::exp(log_lo));
  }
  if (lo.rms_residual() > target_rms) return Fit(t, y, 0.0);

  // The residual grows monotonically with lambda (Green & Silverman 1994, 3.3).
  SmoothingSpline best = std::move(lo);
  for (int k = 0; k < kMaxBisections; ++k) {
    const double log_mid = 0.5 * (log_lo + log_hi);
    if (!(log_mid > log_lo && log_mid < log_hi)) break;  // bracket closed in floating point
    SmoothingSpline mid = Fit(t, y, std::exp(log_mid));
    const double err = mid.rms_residual() - target_rms;
    const bool better = std::abs(err) < std::abs(best.rms_residual() - target_rms);
    if (err > 0.0) {
      log_hi = log_mid;
    } else {
      log_lo = log_mid;
    }
    if (better) best = std::move(mid);
    if (std::abs(err) <= kResidualRelTol * target_rms) break;
  }
  return best;
}

SmoothingSpline::Value SmoothingSpline::EvaluateOnInterval(int i, double t) const noexcept {
  const double h = t_[i + 1] - t_[i];
  const double a = t_[i + 1] - t;
  const double b = t - t_[i];
  const double g0 = gamma_[i];
  const double g1 = gamma_[i + 1];
  Value v;
  v.q = (a * f_[i] + b * f_[i + 1]) / h +
        (a * (a * a - h * h) * g0 + b * (b * b - h * h) * g1) / (6.0 * h);
  v.qd = (f_[i + 1] - f_[i]) / h +
         ((h * h - 3.0 * a * a) * g0 + (3.0 * b * b - h * h) * g1) / (6.0 * h);
  v.qdd = (a * g0 + b * g1) / h;
  return v;
}

SmoothingSpline::Value SmoothingSpline::Evaluate(double t) const noexcept {
  const int n = static_cast<int>(t_.size());
  if (n < 2) return {};
  if (t < t_.front()) {
    const Value end = EvaluateOnInterval(0, t_.front());
    return {end.q + end.qd * (t - t_.front()), end.qd, 0.0};
  }
  if (t > t_.back()) {
    const Value end = EvaluateOnInterval(n - 2, t_.back());
    return {end.q + end.qd * (t - t_.back()), end.qd, 0.0};
  }
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const int i = std::clamp(static_cast<int>(it - t_.begin()) - 1, 0, n - 2);
  return EvaluateOnInterval(i, t);
}

SmoothingSpline::Peak SmoothingSpline::MaxAbsSpeed() const noexcept {
  Peak peak;
  const int n = static_cast<int>(t_.size());
  if (n < 2) return peak;
  auto consider = [&peak](double speed, double t) {
    if (speed > peak.speed) peak = {speed, t};
  };
  consider(std::abs(EvaluateOnInterval(0, t_[0]).qd), t_[0]);
  for (int i = 0; i + 1 < n; ++i) {
    const double g0 = gamma_[i];
    const double g1 = gamma_[i + 1];
    // f' is quadratic here; its vertex is where the linear f'' crosses zero.
    if ((g0 > 0.0 && g1 < 0.0) || (g0 < 0.0 && g1 > 0.0)) {
      const double tv = t_[i] + (t_[i + 1] - t_[i]) * g0 / (g0 - g1);
      consider(std::abs(EvaluateOnInterval(i, tv).qd), tv);
    }
    consider(std::abs(EvaluateOnInterval(i, t_[i + 1]).qd), t_[i + 1]);
  }
  return peak;
}

SmoothingSpline SmoothingSpline::TimeScaled(double new_t_first, double factor) const {
  SmoothingSpline s = *this;
  if (t_.empty()) return s;
  const double t0 = t_.front();
  for (std::size_t k = 0; k < t_.size(); ++k) {
    s.t_[k] = new_t_first + factor * (t_[k] - t0);
    s.gamma_[k] = gamma_[k] / (factor * factor);
  }
  s.lambda_ = lambda_ * factor * factor * factor;
  return s;
}

SmoothingSpline SmoothingSpline::Combination(const SmoothingSpline& a, double ca, const SmoothingSpline& b, double cb,
                                             std::span<const double> y) {
  SmoothingSpline s = a;
  double max_abs = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < s.t_.size(); ++k) {
    s.f_[k] = ca * a.f_[k] + cb * b.f_[k];
    s.gamma_[k] = ca * a.gamma_[k] + cb * b.gamma_[k];
    const double r = y[k] - s.f_[k];
    max_abs = std::max(max_abs, std::abs(r));
    sum2 += r * r;
  }
  s.lambda_ = 0.0;
  s.max_abs_residual_ = max_abs;
  s.rms_residual_ = s.t_.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(s.t_.size()));
  return s;
}

void NaturalSplineRates(std::span<const double> t, std::span<const double> y, std::span<double> yd,
                        std::span<double> ydd, std::span<double> work) noexcept {
  const std::size_t n = t.size();
  // Thomas' algorithm on h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1}
  // = 6 (slope_i - slope_{i-1}), M_0 = M_{n-1} = 0.
  double* c = work.data();      // the eliminated super-diagonal
  double* d = work.data() + n;  // the eliminated right-hand side
  std::fill(ydd.begin(), ydd.begin() + n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double r = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    const double below = i == 1 ? 0.0 : h0;
    const double pivot = 2.0 * (h0 + h1) - below * (i == 1 ? 0.0 : c[i - 1]);
    c[i] = h1 / pivot;
    d[i] = (r - below * (i == 1 ? 0.0 : d[i - 1])) / pivot;
  }
  for (std::size_t i = n - 1; i-- > 1;) ydd[i] = d[i] - c[i] * (i + 2 < n ? ydd[i + 1] : 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    yd[i] = (y[i + 1] - y[i]) / h - h * (2.0 * ydd[i] + ydd[i + 1]) / 6.0;
  }
  if (n >= 2) {
    const double h = t[n - 1] - t[n - 2];
    yd[n - 1] = (y[n - 1] - y[n - 2]) / h + h * (ydd[n - 2] + 2.0 * ydd[n - 1]) / 6.0;
  }
}

NaturalSplineGrid::NaturalSplineGrid(std::span<const double> t)
    : h_(t.size() - 1), inv_h_(t.size() - 1), c_(t.size(), 0.0), inv_pivot_(t.size(), 0.0) {
  const std::size_t n = t.size();
  for (std::size_t i = 0; i + 1 < n; ++i) h_[i] = t[i + 1] - t[i], inv_h_[i] = 1.0 / h_[i];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double below = i == 1 ? 0.0 : h_[i - 1];
    const double pivot = 2.0 * (h_[i - 1] + h_[i]) - below * (i == 1 ? 0.0 : c_[i - 1]);
    c_[i] = h_[i] / pivot, inv_pivot_[i] = 1.0 / pivot;
  }
}

void NaturalSplineGrid::Rates(std::span<const double> y, std::span<double> yd, std::span<double> ydd) const noexcept {
  const std::size_t n = size();
  // ydd holds the eliminated right-hand side, then the back-substitution.
  ydd[0] = ydd[n - 1] = 0.0;
  double previous = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double r = 6.0 * ((y[i + 1] - y[i]) * inv_h_[i] - (y[i] - y[i - 1]) * inv_h_[i - 1]);
    previous = ydd[i] = (r - (i == 1 ? 0.0 : h_[i - 1]) * previous) * inv_pivot_[i];
  }
  for (std::size_t i = n - 1; i-- > 1;) ydd[i] -= c_[i] * ydd[i + 1];
  for (std::size_t i = 0; i + 1 < n; ++i)
    yd[i] = (y[i + 1] - y[i]) * inv_h_[i] - h_[i] * (2.0 * ydd[i] + ydd[i + 1]) / 6.0;
  yd[n - 1] = (y[n - 1] - y[n - 2]) * inv_h_[n - 2] + h_[n - 2] * (ydd[n - 2] + 2.0 * ydd[n - 1]) / 6.0;
}

}  // namespace bipedgen::runtime
