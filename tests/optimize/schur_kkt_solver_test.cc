// The Schur-complement KKT solver against Eigen's dense LU and eigenvalues,
// on matrices built as Ipopt builds its KKT systems (variables, slacks,
// multipliers), node labels shuffled, one triangle given, an entry split in
// two; and the analysis's and factorization's refusals.
#include <bipedgen/optimize/schur_kkt_solver.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace bipedgen::optimize {
namespace {

struct Triplets {
  int n = 0;
  std::vector<int> row, col;  // 1-based, row >= col
  std::vector<double> value;
  void Add(int i, int j, double v) {
    row.push_back(std::max(i, j) + 1), col.push_back(std::min(i, j) + 1), value.push_back(v);
  }
  Eigen::MatrixXd Dense() const {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < value.size(); ++k) {
      K(row[k] - 1, col[k] - 1) += value[k];
      if (row[k] != col[k]) K(col[k] - 1, row[k] - 1) += value[k];
    }
    return K;
  }
};

// [W + Sx, 0, J^T; 0, Ss, -I; J, -I, -delta] over nx variables and m rows of
// `per_row` variables each, the slacks' Ss = 10^U(log_lo, log_hi).
Triplets Kkt(int nx, int m, int per_row, double log_lo, double log_hi, bool indefinite_w, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(log_lo, log_hi);
  const int n = nx + 2 * m;
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  std::shuffle(label.begin(), label.end(), rng);
  Triplets t;
  t.n = n;
  for (int i = 0; i < nx; ++i) {
    t.Add(label[i], label[i], (indefinite_w && i % 3 == 0 ? -2.0 : 2.0) + u(rng));
    if (i > 0) t.Add(label[i], label[i - 1], 0.3 * u(rng));
  }
  std::vector<int> vars(nx);
  std::iota(vars.begin(), vars.end(), 0);
  for (int r = 0; r < m; ++r) {
    const int s = label[nx + r], y = label[nx + m + r];
    t.Add(s, s, std::pow(10.0, e(rng)));
    t.Add(y, s, -1.0);
    if (r % 2 == 0) t.Add(y, y, -1e-8);
    std::shuffle(vars.begin(), vars.end(), rng);
    for (int k = 0; k < per_row; ++k) t.Add(y, label[vars[k]], u(rng));
  }
  // One entry given in two parts, as duplicates are summed.
  t.value.back() *= 0.5;
  t.Add(t.row.back() - 1, t.col.back() - 1, t.value.back());
  return t;
}

struct Factor {
  int flag = 0, negative = 0, needed = 0;
  std::vector<int> ikeep, iw;
  std::vector<double> a;
  int maxfrt = 0, nsteps = 0;
};

int Analysed(Triplets &t, Factor &f, int info[20]) {
  int icntl[30];
  double cntl[5];
  schur_kkt::Initialize(icntl, cntl);
  int n = t.n, nz = static_cast<int>(t.value.size()), liw = 2 * nz + 3 * n + 1, iflag = 0;
  std::vector<int> iw(liw), iw1(2 * n);
  f.ikeep.assign(3 * n, 0);
  double ops = 0;
  schur_kkt::Analyse(&n, &nz, t.row.data(), t.col.data(), iw.data(), &liw, f.ikeep.data(), iw1.data(), &f.nsteps,
                     &iflag, icntl, cntl, info, &ops);
  return info[0];
}

// Analyses and factorizes with the sizes the analysis asks for, times `room`.
Factor Factorized(Triplets &t, double room = 1.0) {
  Factor f;
  int info[20];
  f.flag = Analysed(t, f, info);
  if (f.flag != 0) return f;
  int n = t.n, nz = static_cast<int>(t.value.size());
  int la = static_cast<int>(room * info[4]), liw = static_cast<int>(room * info[5]);
  f.a.assign(std::max(la, nz), 0.0);
  std::copy(t.value.begin(), t.value.end(), f.a.begin());
  f.iw.assign(std::max(liw, 1), 0);
  int icntl[30];
  double cntl[5];
  schur_kkt::Initialize(icntl, cntl);
  std::vector<int> iw1(2 * n);
  schur_kkt::Factorize(&n, &nz, t.row.data(), t.col.data(), f.a.data(), &la, f.iw.data(), &liw, f.ikeep.data(),
                       &f.nsteps, &f.maxfrt, iw1.data(), icntl, cntl, info);
  f.flag = info[0], f.negative = info[14], f.needed = info[1];
  return f;
}

Eigen::VectorXd Solved(Factor &f, int n, const Eigen::VectorXd &r) {
  Eigen::VectorXd z = r;
  std::vector<double> w(f.maxfrt);
  std::vector<int> iw1(f.nsteps);
  int icntl[30];
  double cntl[5];
  schur_kkt::Initialize(icntl, cntl);
  int la = static_cast<int>(f.a.size()), liw = static_cast<int>(f.iw.size());
  schur_kkt::Solve(&n, f.a.data(), &la, f.iw.data(), &liw, w.data(), &f.maxfrt, z.data(), iw1.data(), &f.nsteps, icntl,
                   cntl);
  return z;
}

int NegativeEigenvalues(const Eigen::MatrixXd &K) {
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  return static_cast<int>((lambda.array() < 0).count());
}

TEST(SchurKktSolver, SolvesAsDenseLuAndCountsTheNegativeEigenvalues) {
  for (const bool indefinite : {false, true})
    for (unsigned seed = 1; seed <= 4; ++seed) {
      Triplets t = Kkt(7, 60, 3, -2.0, 2.0, indefinite, seed);
      const Eigen::MatrixXd K = t.Dense();
      Factor f = Factorized(t);
      ASSERT_EQ(f.flag, 0) << "seed " << seed;
      EXPECT_EQ(f.negative, NegativeEigenvalues(K)) << "seed " << seed << (indefinite ? " indefinite" : "");
      const Eigen::VectorXd r = Eigen::VectorXd::Random(t.n);
      const Eigen::VectorXd z = Solved(f, t.n, r), expected = K.fullPivLu().solve(r);
      EXPECT_LT((z - expected).norm(), 1e-10 * expected.norm()) << "seed " << seed;
    }
}

// Slacks near their bounds and far from them: the blocks' eigenvalues span
// some 30 orders, where a dense eigensolver no longer tells the smallest
// ones' signs. The inertia is the one Ipopt asks for, one negative
// eigenvalue per row (W positive definite, the rows [J -I] independent), and
// the backward error stays at rounding.
TEST(SchurKktSolver, KeepsTheBackwardErrorAtRoundingWithExtremeSlackWeights) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const int rows = 200;
    Triplets t = Kkt(12, rows, 4, -8.0, 12.0, false, seed);
    const Eigen::MatrixXd K = t.Dense();
    Factor f = Factorized(t);
    ASSERT_EQ(f.flag, 0);
    EXPECT_EQ(f.negative, rows) << "seed " << seed;
    const Eigen::VectorXd r = Eigen::VectorXd::Random(t.n);
    const Eigen::VectorXd z = Solved(f, t.n, r);
    const double backward = (K * z - r).norm() / (K.norm() * z.norm() + r.norm());
    EXPECT_LT(backward, 1e-14) << "seed " << seed;
  }
}

TEST(SchurKktSolver, ReportsASingularMatrix) {
  Triplets t = Kkt(7, 60, 3, -2.0, 2.0, false, 9);
  // A variable no row uses, its diagonal zero.
  t.n += 1;
  t.Add(t.n - 1, t.n - 1, 0.0);
  EXPECT_EQ(Factorized(t).flag, 3);
}

// A chain has no dense part: every split leaves long paths.
TEST(SchurKktSolver, RefusesAMatrixWithoutFewDenseNodes) {
  Triplets t;
  t.n = 2 * kSchurMaxDense;
  for (int i = 0; i < t.n; ++i) {
    t.Add(i, i, 4.0);
    if (i > 0) t.Add(i, i - 1, 1.0);
  }
  Factor f;
  int info[20];
  EXPECT_EQ(Analysed(t, f, info), -1);
  // The same matrix a tenth as long is within the dense part's size.
  Triplets small;
  small.n = kSchurMaxDense / 10;
  for (int i = 0; i < small.n; ++i) {
    small.Add(i, i, 4.0);
    if (i > 0) small.Add(i, i - 1, 1.0);
  }
  Factor g = Factorized(small);
  EXPECT_EQ(g.flag, 0);
  const Eigen::VectorXd r = Eigen::VectorXd::Random(small.n);
  EXPECT_LT((small.Dense() * Solved(g, small.n, r) - r).norm(), 1e-12 * r.norm());
}

TEST(SchurKktSolver, AsksForMoreRoomWhenItsArraysAreTooSmall) {
  Triplets t = Kkt(7, 60, 3, -2.0, 2.0, false, 3);
  Factor f;
  int info[20];
  ASSERT_EQ(Analysed(t, f, info), 0);
  const int la = info[4], liw = info[5];
  const Factor small = Factorized(t, 0.9);
  EXPECT_TRUE(small.flag == -3 || small.flag == -4) << small.flag;
  EXPECT_TRUE(small.needed == la || small.needed == liw) << small.needed;
  EXPECT_EQ(Factorized(t, 1.0).flag, 0);
}

}  // namespace
}  // namespace bipedgen::optimize
