// Minimum-norm least squares min ||x|| over argmin ||A x - b|| for a sparse A (m x n), with the
// numerical rank and an orthonormal basis of the directions A leaves undetermined (its null
// space). SuiteSparseQR solves it when built with VQG_WITH_SPQR; Eigen's dense complete
// orthogonal decomposition is the reference and the fallback.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace vqgrasp::kinematics {

enum class LeastSquaresMethod {
  kAuto,  ///< SuiteSparseQR when available, else dense
  kSuiteSparseQR,
  kDenseCod,
};

const char* method_name(LeastSquaresMethod method);

struct LeastSquaresOptions {
  /// A direction counts as determined when its pivot exceeds rank_tolerance times the largest
  /// (column norm for SPQR, |R| pivot for the dense decomposition).
  double rank_tolerance = 1e-9;
  LeastSquaresMethod method = LeastSquaresMethod::kAuto;
};

struct LeastSquaresSolution {
  Eigen::VectorXd x;  ///< n
  Eigen::Index rank = 0;
  Eigen::MatrixXd null_space;  ///< n x (n - rank), orthonormal columns
  LeastSquaresMethod method = LeastSquaresMethod::kDenseCod;  ///< the one that ran
};

/// Requires b.size() == A.rows() (ShapeError otherwise). kSuiteSparseQR without SPQR in the
/// build throws ValueError.
LeastSquaresSolution solve_min_norm(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                                    const LeastSquaresOptions& options = {});

}  // namespace vqgrasp::kinematics
