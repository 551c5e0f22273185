// Ipopt's linear systems (the KKT matrix of each iteration) solved by
// condensing onto their dense part. In a problem of few variables and many
// constraint rows, each row's slack and multiplier couple to nothing but the
// variables the row depends on: once the variables are set apart, the rest
// falls into independent blocks of one or two nodes. Each block is inverted
// on its own and the variables' Schur complement, a small dense matrix, is
// factorized: inertia by Haynsworth's additivity, the same number MUMPS
// reports. On the 2-D balance this replaces MUMPS's sparse multifrontal
// factorization of thousands of rows (docs/benchmarks.md).
//
// Ipopt 3.11 takes a linear solver only through its HSL loader: the four
// functions below keep MA27's calling convention, all their state in the
// arrays Ipopt owns (IKEEP from the analysis, A and IW from the
// factorization), so concurrent solves share nothing. RegisterSchurKktSolver
// installs them as "ma27" (LSL_setMA27); a real HSL library is then not used.
#pragma once

namespace bipedgen::optimize {

// The largest block left once the dense nodes are set apart, and the most
// dense nodes; a matrix that needs more is refused by the analysis (INFO(1)
// = -1: Ipopt stops with an error in the step computation).
inline constexpr int kSchurMaxBlock = 8;
inline constexpr int kSchurMaxDense = 600;

// Installs the solver as Ipopt's "ma27". Idempotent and thread-safe.
void RegisterSchurKktSolver();

// MA27's entry points (HSL's documentation of MA27 gives the arguments;
// indices are 1-based, the matrix one triangle of triplets, duplicates
// summed). What is kept of the convention: INFO(1) 0 on success, -3 / -4
// when LIW / LA is too small (the size needed in INFO(2)), 3 when the matrix
// is singular; INFO(5) and INFO(6) the LA and LIW the factorization needs;
// INFO(15) the number of negative eigenvalues; MAXFRT the solve's workspace
// W. Exposed for the tests.
namespace schur_kkt {
void Initialize(int *icntl, double *cntl);
void Analyse(int *n, int *nz, const int *irn, const int *icn, int *iw, int *liw, int *ikeep, int *iw1, int *nsteps,
             int *iflag, int *icntl, double *cntl, int *info, double *ops);
void Factorize(int *n, int *nz, const int *irn, const int *icn, double *a, int *la, int *iw, int *liw, int *ikeep,
               int *nsteps, int *maxfrt, int *iw1, int *icntl, double *cntl, int *info);
void Solve(int *n, double *a, int *la, int *iw, int *liw, double *w, int *maxfrt, double *rhs, int *iw1, int *nsteps,
           int *icntl, double *cntl);
}  // namespace schur_kkt

}  // namespace bipedgen::optimize
