// Minimum-norm least squares by SuiteSparseQR (rank-revealing sparse QR, then the basic solution
// projected off the null space) or by Eigen's complete orthogonal decomposition.
#include "vqgrasp/kinematics/least_squares.hpp"

#include <Eigen/QR>
#include <string>

#include "vqgrasp/support/config.hpp"
#include "vqgrasp/support/error.hpp"

#if VQG_WITH_SPQR
#include <Eigen/SPQRSupport>
#endif

namespace vqgrasp::kinematics {

const char* method_name(LeastSquaresMethod method) {
  switch (method) {
    case LeastSquaresMethod::kAuto:
      return "auto";
    case LeastSquaresMethod::kSuiteSparseQR:
      return "suitesparseqr";
    case LeastSquaresMethod::kDenseCod:
      return "dense-cod";
  }
  return "unknown";
}

namespace {

LeastSquaresSolution solve_dense(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                                 double tolerance) {
  const Eigen::MatrixXd dense(a);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(tolerance);
  cod.compute(dense);
  LeastSquaresSolution s;
  s.method = LeastSquaresMethod::kDenseCod;
  s.x = cod.solve(b);
  s.rank = cod.rank();
  // A P = Q [T11 0; 0 0] Z, so A (P Z^T e_k) = 0 for k >= rank.
  const Eigen::MatrixXd pz = cod.colsPermutation() * cod.matrixZ().transpose();
  s.null_space = pz.rightCols(a.cols() - s.rank);
  return s;
}

#if VQG_WITH_SPQR
Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& m) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  return qr.householderQ() * Eigen::MatrixXd::Identity(m.rows(), m.cols());
}

LeastSquaresSolution solve_spqr(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                                double tolerance) {
  double max_column_norm = 0.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    max_column_norm = std::max(max_column_norm, a.col(j).norm());
  Eigen::SPQR<Eigen::SparseMatrix<double>> qr;
  qr.setPivotThreshold(tolerance * (max_column_norm > 0.0 ? max_column_norm : 1.0));
  qr.compute(a);
  if (qr.info() != Eigen::Success) throw ValueError("SuiteSparseQR failed to factorise the system");
  LeastSquaresSolution s;
  s.method = LeastSquaresMethod::kSuiteSparseQR;
  s.rank = qr.rank();
  const Eigen::VectorXd basic = qr.solve(b);
  const Eigen::Index n = a.cols(), r = s.rank;
  if (r == n) {  // full rank: no null space, and the solution is unique
    s.null_space = Eigen::MatrixXd(n, 0);
    s.x = basic;
    return s;
  }
  // A P = Q [R11 R12; 0 ~0]: the null space is P [-R11^-1 R12; I].
  const Eigen::MatrixXd rr = Eigen::MatrixXd(qr.matrixR()).topRows(r);
  Eigen::MatrixXd kernel(n, n - r);
  kernel.topRows(r) = -rr.leftCols(r).triangularView<Eigen::Upper>().solve(rr.rightCols(n - r));
  kernel.bottomRows(n - r).setIdentity();
  const auto perm = qr.colsPermutation();
  Eigen::MatrixXd permuted(n, n - r);
  for (Eigen::Index i = 0; i < n; ++i) permuted.row(perm.indices()(i)) = kernel.row(i);
  s.null_space = orthonormal_columns(permuted);
  // The basic solution plus any null-space vector fits equally well; the shortest has none.
  s.x = basic - s.null_space * (s.null_space.transpose() * basic);
  return s;
}
#endif

}  // namespace

LeastSquaresSolution solve_min_norm(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                                    const LeastSquaresOptions& options) {
  if (b.size() != a.rows())
    throw ShapeError("solve_min_norm: A is " + std::to_string(a.rows()) + "x" +
                     std::to_string(a.cols()) + " but b has " + std::to_string(b.size()) + " rows");
  switch (options.method) {
    case LeastSquaresMethod::kDenseCod:
      return solve_dense(a, b, options.rank_tolerance);
    case LeastSquaresMethod::kSuiteSparseQR:
#if !VQG_WITH_SPQR
      throw ValueError("this build of vqgrasp has no SuiteSparseQR (VQG_WITH_SPQR is off)");
#endif
    case LeastSquaresMethod::kAuto:
#if VQG_WITH_SPQR
      return solve_spqr(a, b, options.rank_tolerance);
#else
      return solve_dense(a, b, options.rank_tolerance);
#endif
  }
  throw ValueError("unknown least-squares method");
}

}  // namespace vqgrasp::kinematics
