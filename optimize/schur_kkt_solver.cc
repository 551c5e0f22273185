#include <bipedgen/optimize/schur_kkt_solver.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <vector>

#include "HSLLoader.h"

extern "C" {
// LAPACK's symmetric indefinite factorization (Bunch-Kaufman) and its solve.
void dsytrf_(const char *uplo, const int *n, double *a, const int *lda, int *ipiv, double *work, const int *lwork,
             int *info);
void dsytrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda, const int *ipiv,
             double *b, const int *ldb, int *info);
}

namespace bipedgen::optimize {
namespace schur_kkt {
namespace {

// INFO(1) codes (MA27's, as Ipopt reads them).
constexpr int kOk = 0, kRefused = -1, kLiwTooSmall = -3, kLaTooSmall = -4, kSingular = 3;

// IKEEP after the analysis: node i's block (>= 0), or -1 - its place among
// the dense nodes; then its place in its block.
struct Partition {
  int n = 0, blocks = 0, dense = 0;
  const int *of = nullptr;     // ikeep[0, n)
  const int *local = nullptr;  // ikeep[n, 2n)
  bool IsDense(int i) const noexcept { return of[i] < 0; }
  int DensePlace(int i) const noexcept { return -1 - of[i]; }
};

Partition ReadPartition(int n, const int *ikeep) {
  Partition p{.n = n, .of = ikeep, .local = ikeep + n};
  for (int i = 0; i < n; ++i) {
    if (p.of[i] < 0)
      ++p.dense;
    else
      p.blocks = std::max(p.blocks, p.of[i] + 1);
  }
  return p;
}

// The factorization's integer layout in IW, its reals in A after the
// matrix's nz values: per block its nodes (order), its coupling entries to
// the dense nodes (place in the block, dense place; their values in A), and
// where its inverse is; then the Schur complement's factor and pivots.
struct Layout {
  static constexpr int kHeader = 5;  // n, blocks, dense, coupling entries, nz
  int n = 0, blocks = 0, dense = 0, couplings = 0, nz = 0;
  int *block_begin = nullptr;     // [blocks + 1], into order
  int *order = nullptr;           // [n]: the blocks' nodes, then the dense ones
  int *coupling_begin = nullptr;  // [n - dense + 1], per place in order: a node's couplings are contiguous
  int *coupling_dense = nullptr;  // [couplings]
  int *inverse_begin = nullptr;   // [blocks + 1], into the reals after the couplings
  int *pivots = nullptr;          // [dense]: the Schur complement's Bunch-Kaufman pivots (dsytrf)
  double *coupling_value = nullptr;
  double *inverse = nullptr;  // per block its inverse, b x b; then the Schur
                              // complement's LDL^T factor, dense x dense

  static int IntegersNeeded(int n, int blocks, int couplings, int dense) {
    return kHeader + 2 * (blocks + 1) + n + (n - dense + 1) + couplings + dense;
  }
  static long RealsNeeded(int nz, int couplings, long block_reals, int dense) {
    return nz + couplings + block_reals + static_cast<long>(dense) * dense;
  }

  static Layout In(int *iw, double *a) {
    Layout l;
    l.n = iw[0], l.blocks = iw[1], l.dense = iw[2], l.couplings = iw[3], l.nz = iw[4];
    l.Place(iw, a);
    return l;
  }
  void Place(int *iw, double *a) {
    block_begin = iw + kHeader;
    order = block_begin + blocks + 1;
    coupling_begin = order + n;
    coupling_dense = coupling_begin + (n - dense + 1);
    inverse_begin = coupling_dense + couplings;
    pivots = inverse_begin + blocks + 1;
    coupling_value = a + nz;
    inverse = coupling_value + couplings;
  }
  int BlockSize(int b) const noexcept { return block_begin[b + 1] - block_begin[b]; }
  double *SchurFactor() const noexcept { return inverse + inverse_begin[blocks]; }
};

// Replaces the symmetric m x m block (column-major, both triangles) by its
// inverse; returns its negative eigenvalues' count, singular when it has a
// zero one. The blocks of a KKT matrix are a slack and its multiplier,
// [sigma -1; -1 -delta] with sigma up to 1e12 and more: its eigenvalues span
// 24 orders, so the 2 x 2 inverse is the adjugate (exact to rounding), its
// inertia the signs of the determinant and the trace.
int InvertBlock(int m, double *block, bool &singular) {
  if (m == 1) {
    if (!(block[0] != 0.0)) singular = true;
    const int negative = block[0] < 0.0;
    block[0] = 1.0 / block[0];
    return negative;
  }
  if (m == 2) {
    const double p = block[0], q = block[1], r = block[3];
    const double det = p * r - q * q;
    if (!(det != 0.0)) {
      singular = true;
      return 0;
    }
    block[0] = r / det, block[1] = block[2] = -q / det, block[3] = p / det;
    return det < 0.0 ? 1 : (p + r < 0.0 ? 2 : 0);
  }
  Eigen::Map<Eigen::MatrixXd> M(block, m, m);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  int negative = 0;
  for (int k = 0; k < m; ++k) {
    if (!(es.eigenvalues()(k) != 0.0)) singular = true;
    negative += es.eigenvalues()(k) < 0.0;
  }
  M = es.eigenvectors() * es.eigenvalues().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return negative;
}

}  // namespace

void Initialize(int *icntl, double *cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
}

void Analyse(int *n_ptr, int *nz_ptr, const int *irn, const int *icn, int * /*iw*/, int * /*liw*/, int *ikeep,
             int * /*iw1*/, int *nsteps, int * /*iflag*/, int * /*icntl*/, double * /*cntl*/, int *info, double *ops) {
  std::fill(info, info + 20, 0);
  const int n = *n_ptr, nz = *nz_ptr;
  // The graph of the off-diagonal entries, each neighbour once.
  std::vector<int> count(n + 1, 0);
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - 1, c = icn[k] - 1;
    if (r < 0 || r >= n || c < 0 || c >= n) {
      info[0] = kRefused, info[1] = k + 1;
      return;
    }
    if (r != c) ++count[r + 1], ++count[c + 1];
  }
  std::partial_sum(count.begin(), count.end(), count.begin());
  std::vector<int> adjacent(count[n]), fill(count.begin(), count.end() - 1);
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - 1, c = icn[k] - 1;
    if (r != c) adjacent[fill[r]++] = c, adjacent[fill[c]++] = r;
  }
  std::vector<int> degree(n);
  for (int i = 0; i < n; ++i) {
    const auto begin = adjacent.begin() + count[i], end = adjacent.begin() + count[i + 1];
    std::sort(begin, end);
    degree[i] = static_cast<int>(std::unique(begin, end) - begin);
  }
  std::vector<int> by_degree(n);
  std::iota(by_degree.begin(), by_degree.end(), 0);
  std::stable_sort(by_degree.begin(), by_degree.end(), [&](int a, int b) { return degree[a] > degree[b]; });

  // The fewest highest-degree nodes whose removal leaves blocks of at most
  // kSchurMaxBlock nodes (removing more never makes a block larger).
  std::vector<int> parent(n), size(n);
  std::vector<char> dense(n);
  const auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const auto fits = [&](int k) {
    std::fill(dense.begin(), dense.end(), 0);
    for (int j = 0; j < k; ++j) dense[by_degree[j]] = 1;
    std::iota(parent.begin(), parent.end(), 0);
    std::fill(size.begin(), size.end(), 1);
    for (int i = 0; i < n; ++i) {
      if (dense[i]) continue;
      for (int e = count[i]; e < count[i] + degree[i]; ++e) {
        const int j = adjacent[e];
        if (dense[j]) continue;
        int a = root(i), b = root(j);
        if (a == b) continue;
        if (size[a] < size[b]) std::swap(a, b);
        parent[b] = a, size[a] += size[b];
        if (size[a] > kSchurMaxBlock) return false;
      }
    }
    return true;
  };
  int lo = 0, hi = std::min(n, kSchurMaxDense);
  if (!fits(hi)) {
    info[0] = kRefused, info[1] = hi;
    return;
  }
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (fits(mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  fits(lo);

  // Blocks numbered by their first node, places in the order of the nodes.
  int *of = ikeep;
  int *local = ikeep + n;
  std::fill(ikeep, ikeep + 3 * n, 0);
  std::vector<int> block_of_root(n, -1), block_size;
  for (int j = 0; j < lo; ++j) of[by_degree[j]] = -1 - j;
  for (int i = 0; i < n; ++i) {
    if (dense[i]) continue;
    int &b = block_of_root[root(i)];
    if (b < 0) b = static_cast<int>(block_size.size()), block_size.push_back(0);
    of[i] = b, local[i] = block_size[b]++;
  }
  const Partition p = ReadPartition(n, ikeep);
  int couplings = 0;
  for (int k = 0; k < nz; ++k) couplings += p.IsDense(irn[k] - 1) != p.IsDense(icn[k] - 1);
  long block_reals = 0;
  double flops = static_cast<double>(p.dense) * p.dense * p.dense;
  for (const int b : block_size) block_reals += b * b, flops += b * b * b;
  const long la = Layout::RealsNeeded(nz, couplings, block_reals, p.dense);
  if (la > std::numeric_limits<int>::max()) {
    info[0] = kRefused, info[1] = p.dense;
    return;
  }
  info[4] = static_cast<int>(la);
  info[5] = Layout::IntegersNeeded(n, p.blocks, couplings, p.dense);
  *nsteps = 1;
  *ops = flops;
}

void Factorize(int *n_ptr, int *nz_ptr, const int *irn, const int *icn, double *a, int *la, int *iw, int *liw,
               int *ikeep, int * /*nsteps*/, int *maxfrt, int * /*iw1*/, int * /*icntl*/, double * /*cntl*/,
               int *info) {
  std::fill(info, info + 20, 0);
  const int n = *n_ptr, nz = *nz_ptr;
  const Partition p = ReadPartition(n, ikeep);
  std::vector<int> block_size(p.blocks, 0);
  for (int i = 0; i < n; ++i)
    if (!p.IsDense(i)) ++block_size[p.of[i]];
  int couplings = 0;
  for (int k = 0; k < nz; ++k) couplings += p.IsDense(irn[k] - 1) != p.IsDense(icn[k] - 1);
  long block_reals = 0;
  for (const int b : block_size) block_reals += b * b;
  const int integers = Layout::IntegersNeeded(n, p.blocks, couplings, p.dense);
  const long reals = Layout::RealsNeeded(nz, couplings, block_reals, p.dense);
  if (*liw < integers) {
    info[0] = kLiwTooSmall, info[1] = integers;
    return;
  }
  if (*la < reals) {
    info[0] = kLaTooSmall, info[1] = static_cast<int>(reals);
    return;
  }

  Layout l;
  l.n = iw[0] = n, l.blocks = iw[1] = p.blocks, l.dense = iw[2] = p.dense, l.couplings = iw[3] = couplings;
  l.nz = iw[4] = nz;
  l.Place(iw, a);
  l.block_begin[0] = l.inverse_begin[0] = 0;
  int largest_block = 0;
  for (int b = 0; b < p.blocks; ++b) {
    l.block_begin[b + 1] = l.block_begin[b] + block_size[b];
    l.inverse_begin[b + 1] = l.inverse_begin[b] + block_size[b] * block_size[b];
    largest_block = std::max(largest_block, block_size[b]);
  }
  const int first_dense = l.block_begin[p.blocks];
  const auto place = [&](int i) {
    return p.IsDense(i) ? first_dense + p.DensePlace(i) : l.block_begin[p.of[i]] + p.local[i];
  };
  for (int i = 0; i < n; ++i) l.order[place(i)] = i;
  std::fill(l.coupling_begin, l.coupling_begin + first_dense + 1, 0);
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - 1, c = icn[k] - 1;
    if (p.IsDense(r) != p.IsDense(c)) ++l.coupling_begin[place(p.IsDense(r) ? c : r) + 1];
  }
  std::partial_sum(l.coupling_begin, l.coupling_begin + first_dense + 1, l.coupling_begin);

  // The matrix into the blocks, the couplings and the dense part.
  const int d = p.dense;
  double *schur = l.SchurFactor();
  // The Schur complement's lower triangle, all dsytrf reads.
  const auto lower = [schur, d](int i, int j) -> double & {
    return schur[static_cast<long>(std::min(i, j)) * d + std::max(i, j)];
  };
  std::fill(l.inverse, schur + static_cast<long>(d) * d, 0.0);
  std::vector<int> by_dense_begin(d + 1, 0), by_dense(couplings);  // the coupling triplets by dense place
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - 1, c = icn[k] - 1;
    const double v = a[k];
    if (p.IsDense(r) && p.IsDense(c)) {
      const int i = p.DensePlace(r), j = p.DensePlace(c);
      lower(i, j) += v;
    } else if (!p.IsDense(r) && !p.IsDense(c)) {
      if (p.of[r] != p.of[c]) {  // not the analysed structure
        info[0] = kRefused;
        return;
      }
      const int b = p.of[r], m = block_size[b], i = p.local[r], j = p.local[c];
      double *block = l.inverse + l.inverse_begin[b];
      block[i * m + j] += v;
      if (i != j) block[j * m + i] += v;
    } else {
      ++by_dense_begin[p.DensePlace(p.IsDense(r) ? r : c) + 1];
    }
  }
  // Each node's couplings in its range by dense place: the rank-one terms
  // below then fall in the lower triangle in order.
  std::partial_sum(by_dense_begin.begin(), by_dense_begin.end(), by_dense_begin.begin());
  for (int k = 0; k < nz; ++k) {
    const int r = irn[k] - 1, c = icn[k] - 1;
    if (p.IsDense(r) != p.IsDense(c)) by_dense[by_dense_begin[p.DensePlace(p.IsDense(r) ? r : c)]++] = k;
  }
  std::vector<int> cursor(l.coupling_begin, l.coupling_begin + first_dense);
  for (const int k : by_dense) {
    const int r = irn[k] - 1, c = icn[k] - 1;
    const int e = cursor[place(p.IsDense(r) ? c : r)]++;
    l.coupling_dense[e] = p.DensePlace(p.IsDense(r) ? r : c), l.coupling_value[e] = a[k];
  }

  // Each block inverted, its part of the Schur complement taken off:
  // S -= K_Db K_bb^-1 K_bD.
  int negative = 0;
  bool singular = false;
  std::vector<int> columns, slot(d, -1);
  std::vector<double> coupling, t;
  for (int b = 0; b < p.blocks; ++b) {
    const int m = block_size[b];
    double *inverse = l.inverse + l.inverse_begin[b];
    negative += InvertBlock(m, inverse, singular);
    const int *begin = l.coupling_begin + l.block_begin[b];
    const int e0 = begin[0], e1 = begin[m];
    // A slack's block: only the multiplier couples, a rank-one term.
    int coupled = -1, coupled_nodes = 0;
    for (int i = 0; i < m; ++i)
      if (begin[i + 1] > begin[i]) coupled = i, ++coupled_nodes;
    if (coupled_nodes <= 1) {
      if (coupled < 0) continue;
      // Its entries by dense place, so the pair (e, f <= e) is in the lower
      // triangle at (d_e, d_f).
      const int *dense_of = l.coupling_dense;
      const double *value = l.coupling_value;
      const double w = inverse[coupled * m + coupled];
      for (int f = e0; f < e1; ++f) {
        double *column = schur + static_cast<long>(dense_of[f]) * d;
        const double wf = w * value[f];
        column[dense_of[f]] -= wf * value[f];
        // Two entries at one dense node are both (e, f) and (f, e) on its diagonal.
        for (int e = f + 1; e < e1; ++e)
          column[dense_of[e]] -= (dense_of[e] == dense_of[f] ? 2.0 : 1.0) * wf * value[e];
      }
      continue;
    }
    columns.clear();
    for (int e = e0; e < e1; ++e)
      if (slot[l.coupling_dense[e]] < 0)
        slot[l.coupling_dense[e]] = static_cast<int>(columns.size()), columns.push_back(l.coupling_dense[e]);
    const int q = static_cast<int>(columns.size());
    coupling.assign(static_cast<std::size_t>(m) * q, 0.0);  // K_bD on its columns, column-major
    for (int i = 0; i < m; ++i)
      for (int e = l.coupling_begin[l.block_begin[b] + i]; e < l.coupling_begin[l.block_begin[b] + i + 1]; ++e)
        coupling[slot[l.coupling_dense[e]] * m + i] += l.coupling_value[e];
    for (const int c : columns) slot[c] = -1;
    t.assign(static_cast<std::size_t>(m) * q, 0.0);  // K_bb^-1 K_bD
    for (int j = 0; j < q; ++j)
      for (int k = 0; k < m; ++k)
        for (int i = 0; i < m; ++i) t[j * m + i] += inverse[k * m + i] * coupling[j * m + k];
    for (int i = 0; i < q; ++i)
      for (int j = 0; j <= i; ++j) {
        double s = 0.0;
        for (int k = 0; k < m; ++k) s += coupling[i * m + k] * t[j * m + k];
        lower(columns[i], columns[j]) -= s;
      }
  }
  // The Schur complement by Bunch-Kaufman (LAPACK dsytrf, lower triangle):
  // its inertia that of D's 1 x 1 and 2 x 2 blocks.
  if (d > 0) {
    char uplo = 'L';
    int lwork = -1, status = 0;
    double query = 0.0;
    dsytrf_(&uplo, &d, schur, &d, l.pivots, &query, &lwork, &status);
    lwork = std::max(1, static_cast<int>(query));
    std::vector<double> work(lwork);
    dsytrf_(&uplo, &d, schur, &d, l.pivots, work.data(), &lwork, &status);
    if (status > 0) singular = true;
    for (int k = 0; k < d; ++k) {
      const double dkk = schur[static_cast<long>(k) * d + k];
      if (l.pivots[k] > 0) {
        negative += dkk < 0.0;
      } else {  // a 2 x 2 block in rows k, k + 1
        const double off = schur[static_cast<long>(k) * d + k + 1], next = schur[static_cast<long>(k + 1) * d + k + 1];
        const double det = dkk * next - off * off;
        negative += det < 0.0 ? 1 : (dkk + next < 0.0 ? 2 : 0);
        ++k;
      }
    }
  }
  info[14] = negative;
  *maxfrt = std::max(1, d + 2 * largest_block);
  if (singular) info[0] = kSingular;
}

// K z = r for r in rhs, blocks b and dense part D:
//   w_b = K_bb^-1 r_b;
//   z_D = S^-1 (r_D - sum_b K_Db w_b);
//   z_b = w_b - K_bb^-1 K_bD z_D.
void Solve(int * /*n*/, double *a, int * /*la*/, int *iw, int * /*liw*/, double *w, int * /*maxfrt*/, double *rhs,
           int * /*iw1*/, int * /*nsteps*/, int * /*icntl*/, double * /*cntl*/) {
  const Layout l = Layout::In(iw, a);
  const int d = l.dense;
  const int first_dense = l.block_begin[l.blocks];
  double *dense = w;      // [d]
  double *block = w + d;  // [2 largest block]
  const auto apply = [](int m, const double *inverse, const double *x, double *y) {
    for (int i = 0; i < m; ++i) {
      double s = 0.0;
      for (int k = 0; k < m; ++k) s += inverse[k * m + i] * x[k];
      y[i] = s;
    }
  };
  for (int b = 0; b < l.blocks; ++b) {
    const int m = l.BlockSize(b);
    const int *nodes = l.order + l.block_begin[b];
    for (int i = 0; i < m; ++i) block[i] = rhs[nodes[i]];
    apply(m, l.inverse + l.inverse_begin[b], block, block + m);
    for (int i = 0; i < m; ++i) rhs[nodes[i]] = block[m + i];
  }
  for (int j = 0; j < d; ++j) dense[j] = rhs[l.order[first_dense + j]];
  for (int i = 0; i < first_dense; ++i) {
    const double wi = rhs[l.order[i]];
    for (int e = l.coupling_begin[i]; e < l.coupling_begin[i + 1]; ++e)
      dense[l.coupling_dense[e]] -= l.coupling_value[e] * wi;
  }
  if (d > 0) {
    const char uplo = 'L';
    const int one = 1;
    int status = 0;
    dsytrs_(&uplo, &d, &one, l.SchurFactor(), &d, l.pivots, dense, &d, &status);
  }
  for (int j = 0; j < d; ++j) rhs[l.order[first_dense + j]] = dense[j];
  for (int b = 0; b < l.blocks; ++b) {
    const int m = l.BlockSize(b);
    const int *nodes = l.order + l.block_begin[b];
    for (int i = 0; i < m; ++i) {
      double s = 0.0;
      for (int e = l.coupling_begin[l.block_begin[b] + i]; e < l.coupling_begin[l.block_begin[b] + i + 1]; ++e)
        s += l.coupling_value[e] * dense[l.coupling_dense[e]];
      block[i] = s;
    }
    apply(m, l.inverse + l.inverse_begin[b], block, block + m);
    for (int i = 0; i < m; ++i) rhs[nodes[i]] -= block[m + i];
  }
}

}  // namespace schur_kkt

void RegisterSchurKktSolver() {
  static std::once_flag once;
  std::call_once(
      once, [] { LSL_setMA27(&schur_kkt::Analyse, &schur_kkt::Factorize, &schur_kkt::Solve, &schur_kkt::Initialize); });
}

}  // namespace bipedgen::optimize
