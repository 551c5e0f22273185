#include <bipedgen/runtime/smoothing_spline.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <bipedgen/model/input_error.h>

namespace bipedgen::runtime {
namespace {

// Uneven knots on [0, span]: spacing varies by +-40 % so no test relies on a
// uniform grid.
std::vector<double> UnevenKnots(int n, double span) {
  std::vector<double> t(n);
  double acc = 0.0;
  for (int i = 0; i < n; ++i) {
    t[i] = acc;
    acc += 1.0 + 0.4 * std::sin(1.7 * i + 0.3);
  }
  for (double& v : t) v *= span / t.back();
  return t;
}

// Deterministic pseudo-noise, uniform in [-amplitude, amplitude]: mt19937's
// sequence is fixed by the standard (the distributions are not).
std::vector<double> UniformNoise(int n, double amplitude, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::vector<double> e(n);
  for (double& v : e) {
    const double u = static_cast<double>(gen()) / 4294967296.0;  // [0, 1)
    v = amplitude * (2.0 * u - 1.0);
  }
  return e;
}

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

struct NoisySine {
  std::vector<double> t, y, noise;
  double sigma = 0.0;  // standard deviation of the noise
};

NoisySine MakeNoisySine(int n, double amplitude) {
  NoisySine d;
  d.t = UnevenKnots(n, 2.0 * 3.14159);
  d.noise = UniformNoise(n, amplitude, 12345u);
  d.y.resize(n);
  for (int i = 0; i < n; ++i) d.y[i] = std::sin(d.t[i]) + d.noise[i];
  d.sigma = amplitude / std::sqrt(3.0);
  return d;
}

TEST(SmoothingSplineTest, InterpolatesTheKnotsWithLambdaZero) {
  const NoisySine d = MakeNoisySine(40, 0.1);
  const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, 0.0);
  for (std::size_t i = 0; i < d.t.size(); ++i) {
    EXPECT_NEAR(s.Evaluate(d.t[i]).q, d.y[i], 1e-12) << "knot " << i;
  }
  EXPECT_EQ(s.lambda(), 0.0);
  EXPECT_EQ(s.max_abs_residual(), 0.0);
  EXPECT_EQ(s.rms_residual(), 0.0);
  EXPECT_EQ(s.size(), 40);
  EXPECT_EQ(s.t_first(), d.t.front());
  EXPECT_EQ(s.t_last(), d.t.back());
}

// A straight line has no curvature to penalise, so it is its own smoothing
// spline for every lambda, and a natural spline extends it exactly.
TEST(SmoothingSplineTest, ReproducesAStraightLineForAnyLambda) {
  const std::vector<double> t = UnevenKnots(12, 3.0);
  std::vector<double> y;
  for (double ti : t) y.push_back(2.0 - 3.0 * ti);
  for (double lambda : {0.0, 1e-3, 1.0, 1e6}) {
    const SmoothingSpline s = SmoothingSpline::Fit(t, y, lambda);
    EXPECT_LT(s.max_abs_residual(), 1e-12) << "lambda " << lambda;
    for (double x : {-1.0, 0.0, 0.37, 1.5, 2.99, 3.0, 4.5}) {
      const SmoothingSpline::Value v = s.Evaluate(x);
      EXPECT_NEAR(v.q, 2.0 - 3.0 * x, 1e-11) << "lambda " << lambda << " t " << x;
      EXPECT_NEAR(v.qd, -3.0, 1e-10) << "lambda " << lambda << " t " << x;
      EXPECT_NEAR(v.qdd, 0.0, 1e-9) << "lambda " << lambda << " t " << x;
    }
  }
}

// A cubic with p'' != 0 at the ends is not a natural spline, so the natural
// interpolant differs from it near the ends; the end error decays by
// 2 - sqrt(3) ~ 0.27 per knot, so in the middle it is the cubic to rounding.
TEST(SmoothingSplineTest, InterpolatesACubicExactlyAwayFromTheEnds) {
  auto p = [](double x) { return ((x - 2.0) * x + 0.5) * x + 1.0; };  // x^3 - 2x^2 + 0.5x + 1
  auto dp = [](double x) { return (3.0 * x - 4.0) * x + 0.5; };
  auto ddp = [](double x) { return 6.0 * x - 4.0; };
  const int n = 101;
  std::vector<double> t(n), y(n);
  for (int i = 0; i < n; ++i) {
    t[i] = i / 100.0;
    y[i] = p(t[i]);
  }
  const SmoothingSpline s = SmoothingSpline::Fit(t, y, 0.0);
  for (double x = 0.3; x <= 0.7; x += 0.0037) {
    const SmoothingSpline::Value v = s.Evaluate(x);
    EXPECT_NEAR(v.q, p(x), 1e-13) << x;
    EXPECT_NEAR(v.qd, dp(x), 1e-10) << x;
    EXPECT_NEAR(v.qdd, ddp(x), 1e-8) << x;
  }
  // The natural end condition: f''(0) = 0 although p''(0) = -4.
  EXPECT_EQ(s.Evaluate(0.0).qdd, 0.0);
  EXPECT_GT(std::abs(s.Evaluate(0.005).q - p(0.005)), 1e-7);
}

TEST(SmoothingSplineTest, DerivativesAgreeWithCentralDifferences) {
  const NoisySine d = MakeNoisySine(30, 0.1);
  for (double lambda : {0.0, 1e-2}) {
    const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, lambda);
    double qd_scale = 0.0, qdd_scale = 0.0;
    for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
      const SmoothingSpline::Value v = s.Evaluate(d.t[i]);
      qd_scale = std::max(qd_scale, std::abs(v.qd));
      qdd_scale = std::max(qdd_scale, std::abs(v.qdd));
    }
    const double step = 1e-6;
    for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
      for (double frac : {0.13, 0.5, 0.91}) {
        const double x = d.t[i] + frac * (d.t[i + 1] - d.t[i]);
        const SmoothingSpline::Value v = s.Evaluate(x);
        const SmoothingSpline::Value lo = s.Evaluate(x - step);
        const SmoothingSpline::Value hi = s.Evaluate(x + step);
        EXPECT_NEAR(v.qd, (hi.q - lo.q) / (2.0 * step), 1e-6 * qd_scale) << x;
        EXPECT_NEAR(v.qdd, (hi.qd - lo.qd) / (2.0 * step), 1e-6 * qdd_scale) << x;
      }
    }
  }
}

TEST(SmoothingSplineTest, IsTwiceContinuouslyDifferentiableAcrossKnots) {
  const NoisySine d = MakeNoisySine(30, 0.1);
  for (double lambda : {0.0, 1e-2}) {
    const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, lambda);
    const double eps = 1e-9;
    for (std::size_t i = 1; i + 1 < d.t.size(); ++i) {
      const SmoothingSpline::Value lo = s.Evaluate(d.t[i] - eps);
      const SmoothingSpline::Value hi = s.Evaluate(d.t[i] + eps);
      // Across 2e-9 each value may change by its derivative times 2e-9 (f''' is
      // at most ~1e3 here), nothing more: a jump would be of order 1.
      EXPECT_NEAR(lo.q, hi.q, 1e-8) << "knot " << i;
      EXPECT_NEAR(lo.qd, hi.qd, 1e-6) << "knot " << i;
      EXPECT_NEAR(lo.qdd, hi.qdd, 1e-5) << "knot " << i;
    }
  }
}

TEST(SmoothingSplineTest, ExtrapolatesLinearlyWithTheEndSlope) {
  const NoisySine d = MakeNoisySine(20, 0.1);
  const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, 1e-3);
  const SmoothingSpline::Value first = s.Evaluate(s.t_first());
  const SmoothingSpline::Value last = s.Evaluate(s.t_last());
  EXPECT_EQ(first.qdd, 0.0);
  EXPECT_NEAR(last.qdd, 0.0, 1e-15);
  for (double dt : {1e-9, 0.5, 3.0}) {
    const SmoothingSpline::Value before = s.Evaluate(s.t_first() - dt);
    EXPECT_NEAR(before.q, first.q - dt * first.qd, 1e-12);
    EXPECT_EQ(before.qd, first.qd);
    EXPECT_EQ(before.qdd, 0.0);
    const SmoothingSpline::Value after = s.Evaluate(s.t_last() + dt);
    EXPECT_NEAR(after.q, last.q + dt * last.qd, 1e-12);
    EXPECT_NEAR(after.qd, last.qd, 1e-15);
    EXPECT_EQ(after.qdd, 0.0);
  }
}

// The banded LDL^T against a dense solve of a different formula of the same
// spline: f = (I + lambda Q R^-1 Q^T)^-1 y (Green & Silverman 1994, 2.19).
TEST(SmoothingSplineTest, AgreesWithADenseSolutionOfTheSameProblem) {
  const NoisySine d = MakeNoisySine(25, 0.2);
  const int n = static_cast<int>(d.t.size());
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n - 2);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n - 2, n - 2);
  for (int j = 0; j < n - 2; ++j) {
    const double h0 = d.t[j + 1] - d.t[j];
    const double h1 = d.t[j + 2] - d.t[j + 1];
    q(j, j) = 1.0 / h0;
    q(j + 1, j) = -1.0 / h0 - 1.0 / h1;
    q(j + 2, j) = 1.0 / h1;
    r(j, j) = (h0 + h1) / 3.0;
    if (j + 1 < n - 2) r(j, j + 1) = r(j + 1, j) = h1 / 6.0;
  }
  const Eigen::Map<const Eigen::VectorXd> y(d.y.data(), n);
  const Eigen::MatrixXd k = q * r.ldlt().solve(q.transpose());
  for (double lambda : {1e-4, 1e-2, 1.0}) {
    const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) + lambda * k;
    const Eigen::VectorXd f = a.ldlt().solve(y);
    const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, lambda);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(s.Evaluate(d.t[i]).q, f[i], 1e-11) << "lambda " << lambda << " knot " << i;
    }
    EXPECT_NEAR(s.rms_residual(), std::sqrt((y - f).squaredNorm() / n), 1e-12);
    EXPECT_NEAR(s.max_abs_residual(), (y - f).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(SmoothingSplineTest, LargeLambdaApproachesTheLeastSquaresLine) {
  const NoisySine d = MakeNoisySine(50, 0.1);
  const int n = static_cast<int>(d.t.size());
  Eigen::MatrixXd x(n, 2);
  for (int i = 0; i < n; ++i) x.row(i) << 1.0, d.t[i];
  const Eigen::Map<const Eigen::VectorXd> y(d.y.data(), n);
  const Eigen::Vector2d line = x.colPivHouseholderQr().solve(y);
  const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, 1e12);
  for (int i = 0; i < n; ++i) {
    const SmoothingSpline::Value v = s.Evaluate(d.t[i]);
    EXPECT_NEAR(v.q, line[0] + line[1] * d.t[i], 1e-6) << i;
    EXPECT_NEAR(v.qd, line[1], 1e-6) << i;
  }
  EXPECT_NEAR(s.rms_residual(), std::sqrt((y - x * line).squaredNorm() / n), 1e-9);
  // And the residual grows with lambda on the way there.
  double previous = 0.0;
  for (double lambda : {0.0, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e12}) {
    const double rms = SmoothingSpline::Fit(d.t, d.y, lambda).rms_residual();
    EXPECT_GE(rms, previous) << lambda;
    previous = rms;
  }
}

TEST(SmoothingSplineTest, FitToResidualHitsTheTarget) {
  const NoisySine d = MakeNoisySine(80, 0.1);
  for (double target : {0.001, 0.02, 0.05, 0.1, 0.3}) {
    const SmoothingSpline s = SmoothingSpline::FitToResidual(d.t, d.y, target);
    EXPECT_NEAR(s.rms_residual(), target, 1e-3 * target) << target;
    EXPECT_GT(s.lambda(), 0.0);
    // The reported residual is the one Evaluate shows.
    std::vector<double> e;
    for (std::size_t i = 0; i < d.t.size(); ++i) e.push_back(d.y[i] - s.Evaluate(d.t[i]).q);
    EXPECT_NEAR(Rms(e), s.rms_residual(), 1e-12);
    // Deterministic: the same call gives the same lambda, bit for bit.
    EXPECT_EQ(SmoothingSpline::FitToResidual(d.t, d.y, target).lambda(), s.lambda());
  }
  EXPECT_EQ(SmoothingSpline::FitToResidual(d.t, d.y, 0.0).lambda(), 0.0);
}

TEST(SmoothingSplineTest, FitToResidualReturnsTheLineWhenItIsWithinTarget) {
  const NoisySine d = MakeNoisySine(50, 0.1);
  const double line_rms = SmoothingSpline::Fit(d.t, d.y, 1e15).rms_residual();
  const SmoothingSpline s = SmoothingSpline::FitToResidual(d.t, d.y, 2.0 * line_rms);
  EXPECT_LE(s.rms_residual(), 2.0 * line_rms);
  EXPECT_NEAR(s.rms_residual(), line_rms, 1e-9);
  EXPECT_NEAR(s.Evaluate(d.t[10]).qdd, 0.0, 1e-6);
  // Constant data: every lambda fits exactly; the spline is the constant.
  const std::vector<double> zeros(d.t.size(), 0.0);
  const SmoothingSpline z = SmoothingSpline::FitToResidual(d.t, zeros, 0.01);
  EXPECT_EQ(z.rms_residual(), 0.0);
  EXPECT_EQ(z.Evaluate(1.234).q, 0.0);
  EXPECT_EQ(z.MaxAbsSpeed().speed, 0.0);
}

// The point of smoothing, as a property: the spline fitted to the noise level
// is closer to the true curve than the data are, and its derivatives are far
// closer than the interpolant's.
TEST(SmoothingSplineTest, SmoothedSplineIsCloserToTheTruthThanTheData) {
  const NoisySine d = MakeNoisySine(200, 0.05);
  const SmoothingSpline smooth = SmoothingSpline::FitToResidual(d.t, d.y, d.sigma);
  const SmoothingSpline interp = SmoothingSpline::Fit(d.t, d.y, 0.0);
  std::vector<double> err_q, err_qd_smooth, err_qd_interp, err_qdd_smooth, err_qdd_interp;
  for (std::size_t i = 0; i < d.t.size(); ++i) {
    err_q.push_back(smooth.Evaluate(d.t[i]).q - std::sin(d.t[i]));
  }
  for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
    const double x = 0.5 * (d.t[i] + d.t[i + 1]);
    const SmoothingSpline::Value vs = smooth.Evaluate(x);
    const SmoothingSpline::Value vi = interp.Evaluate(x);
    err_qd_smooth.push_back(vs.qd - std::cos(x));
    err_qd_interp.push_back(vi.qd - std::cos(x));
    err_qdd_smooth.push_back(vs.qdd + std::sin(x));
    err_qdd_interp.push_back(vi.qdd + std::sin(x));
  }
  EXPECT_LT(Rms(err_q), 0.5 * Rms(d.noise));
  EXPECT_LT(Rms(err_qd_smooth), 0.05 * Rms(err_qd_interp));
  EXPECT_LT(Rms(err_qdd_smooth), 0.01 * Rms(err_qdd_interp));
}

TEST(SmoothingSplineTest, MaxAbsSpeedBoundsEverySampledSpeed) {
  const NoisySine d = MakeNoisySine(40, 0.1);
  for (double lambda : {0.0, 1e-3}) {
    const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, lambda);
    const SmoothingSpline::Peak peak = s.MaxAbsSpeed();
    double dense = 0.0;
    for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
      for (int k = 0; k <= 1000; ++k) {
        const double x = d.t[i] + (d.t[i + 1] - d.t[i]) * k / 1000.0;
        dense = std::max(dense, std::abs(s.Evaluate(x).qd));
      }
    }
    EXPECT_LE(dense, peak.speed * (1.0 + 1e-14));
    EXPECT_NEAR(dense, peak.speed, 1e-5 * peak.speed);
    EXPECT_NEAR(std::abs(s.Evaluate(peak.t).qd), peak.speed, 1e-14 * peak.speed);
  }
}

// TimeScaled is the same curve on a stretched axis, and it is exactly the
// smoothing spline of the same data there with lambda * factor^3.
TEST(SmoothingSplineTest, TimeScaledCopyIsTheRefitOnTheScaledAxis) {
  const NoisySine d = MakeNoisySine(30, 0.1);
  const SmoothingSpline s = SmoothingSpline::Fit(d.t, d.y, 2e-3);
  const double factor = 4.8;
  const double t0 = 10.0;
  const SmoothingSpline g = s.TimeScaled(t0, factor);
  std::vector<double> scaled_t;
  for (double x : d.t) scaled_t.push_back(t0 + factor * (x - d.t.front()));
  const SmoothingSpline refit =
      SmoothingSpline::Fit(scaled_t, d.y, 2e-3 * factor * factor * factor);
  EXPECT_DOUBLE_EQ(g.lambda(), refit.lambda());
  EXPECT_EQ(g.rms_residual(), s.rms_residual());
  EXPECT_EQ(g.t_first(), t0);
  EXPECT_NEAR(g.t_last(), t0 + factor * (d.t.back() - d.t.front()), 1e-12);
  for (double x = -0.5; x < 7.0; x += 0.0913) {
    const double xs = t0 + factor * (x - d.t.front());
    const SmoothingSpline::Value v = s.Evaluate(x);
    const SmoothingSpline::Value w = g.Evaluate(xs);
    const SmoothingSpline::Value r = refit.Evaluate(xs);
    EXPECT_NEAR(w.q, v.q, 1e-12) << x;
    EXPECT_NEAR(w.qd, v.qd / factor, 1e-12) << x;
    EXPECT_NEAR(w.qdd, v.qdd / (factor * factor), 1e-12) << x;
    EXPECT_NEAR(r.q, w.q, 1e-10) << x;
    EXPECT_NEAR(r.qd, w.qd, 1e-10) << x;
    EXPECT_NEAR(r.qdd, w.qdd, 1e-10) << x;
  }
  EXPECT_NEAR(g.MaxAbsSpeed().speed, s.MaxAbsSpeed().speed / factor, 1e-14);
}

TEST(SmoothingSplineTest, EmptySplineEvaluatesToZero) {
  const SmoothingSpline s;
  const SmoothingSpline::Value v = s.Evaluate(1.0);
  EXPECT_EQ(v.q, 0.0);
  EXPECT_EQ(v.qd, 0.0);
  EXPECT_EQ(v.qdd, 0.0);
  EXPECT_EQ(s.MaxAbsSpeed().speed, 0.0);
  EXPECT_EQ(s.size(), 0);
}

// Each bad input throws InputError naming the entry point.
void ExpectFitError(const std::vector<double>& t, const std::vector<double>& y, double lambda,
                    const std::string& what) {
  try {
    (void)SmoothingSpline::Fit(t, y, lambda);
    ADD_FAILURE() << "no InputError for: " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.parts().what, what);
    EXPECT_NE(e.parts().where.find("SmoothingSpline::Fit"), std::string::npos) << e.what();
    EXPECT_FALSE(e.parts().expected.empty());
    EXPECT_FALSE(e.parts().got.empty());
    EXPECT_FALSE(e.parts().hint.empty());
  }
}

TEST(SmoothingSplineTest, RejectsBadInput) {
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0, 4.0};
  const std::vector<double> y{0.0, 1.0, 0.0, 1.0, 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ExpectFitError({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0}, 0.0,
                 "too few points for a cubic smoothing spline");
  ExpectFitError({}, {}, 0.0, "too few points for a cubic smoothing spline");
  ExpectFitError(t, {0.0, 1.0, 0.0, 1.0}, 0.0, "time and value counts differ");
  ExpectFitError({0.0, 1.0, 1.0, 3.0, 4.0}, y, 0.0, "time not strictly increasing");
  ExpectFitError({0.0, 1.0, 3.0, 2.0, 4.0}, y, 0.0, "time not strictly increasing");
  ExpectFitError(t, {0.0, 1.0, nan, 1.0, 0.0}, 0.0, "non-finite sample");
  ExpectFitError({0.0, 1.0, 2.0, inf, 4.0}, y, 0.0, "non-finite sample");
  ExpectFitError(t, y, -1e-9, "invalid smoothing parameter");
  ExpectFitError(t, y, nan, "invalid smoothing parameter");
  ExpectFitError(t, y, inf, "invalid smoothing parameter");
  EXPECT_THROW((void)SmoothingSpline::FitToResidual(t, y, -0.1), InputError);
  EXPECT_THROW((void)SmoothingSpline::FitToResidual(t, y, nan), InputError);
  const std::vector<double> three{0.0, 1.0, 2.0};
  EXPECT_THROW((void)SmoothingSpline::FitToResidual(three, three, 0.1), InputError);
  EXPECT_NO_THROW((void)SmoothingSpline::Fit(t, y, 0.0));
}

}  // namespace
}  // namespace bipedgen::runtime
