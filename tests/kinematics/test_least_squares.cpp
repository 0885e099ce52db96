// Minimum-norm least squares: SuiteSparseQR against the dense complete orthogonal decomposition
// and against the SVD pseudo-inverse, on full-rank and rank-deficient systems.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "vqgrasp/kinematics/least_squares.hpp"
#include "vqgrasp/support/config.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {

// m x n with the given rank (columns beyond the rank are combinations of earlier ones, and one
// column is left empty when rank < n - 1), stored sparse.
Eigen::SparseMatrix<double> test_matrix(int m, int n, int rank, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd basis(m, rank), mix(rank, n);
  for (int i = 0; i < basis.size(); ++i) basis.data()[i] = g(rng);
  for (int i = 0; i < mix.size(); ++i) mix.data()[i] = g(rng);
  Eigen::MatrixXd dense = basis * mix;
  if (rank < n - 1) dense.col(n - 1).setZero();
  return dense.sparseView();
}

Eigen::VectorXd pseudo_inverse_solution(const Eigen::SparseMatrix<double>& a,
                                        const Eigen::VectorXd& b) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(a),
                                        Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-9);
  return svd.solve(b);
}

void check(int m, int n, int rank, LeastSquaresMethod method) {
  const Eigen::SparseMatrix<double> a = test_matrix(m, n, rank, 17 + rank);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::VectorXd b(m);
  for (int i = 0; i < m; ++i) b(i) = g(rng);
  const LeastSquaresSolution s = solve_min_norm(a, b, {1e-9, method});
  EXPECT_EQ(s.rank, rank);
  ASSERT_EQ(s.null_space.cols(), n - rank);
  EXPECT_LT((Eigen::MatrixXd(a) * s.null_space).norm(), 1e-9);
  EXPECT_LT(
      (s.null_space.transpose() * s.null_space - Eigen::MatrixXd::Identity(n - rank, n - rank))
          .norm(),
      1e-9);
  EXPECT_LT((s.x - pseudo_inverse_solution(a, b)).norm(), 1e-8 * (1 + s.x.norm()));
}

TEST(LeastSquares, DenseFullRank) {
  check(40, 10, 10, LeastSquaresMethod::kDenseCod);
}
TEST(LeastSquares, DenseRankDeficient) {
  check(40, 12, 7, LeastSquaresMethod::kDenseCod);
}

#if VQG_WITH_SPQR
TEST(LeastSquares, SuiteSparseQrFullRank) {
  check(40, 10, 10, LeastSquaresMethod::kSuiteSparseQR);
}
TEST(LeastSquares, SuiteSparseQrRankDeficient) {
  check(40, 12, 7, LeastSquaresMethod::kSuiteSparseQR);
}
TEST(LeastSquares, AutoUsesSuiteSparseQr) {
  const LeastSquaresSolution s = solve_min_norm(test_matrix(5, 3, 3, 1), Eigen::VectorXd::Ones(5));
  EXPECT_EQ(s.method, LeastSquaresMethod::kSuiteSparseQR);
}
#else
TEST(LeastSquares, AutoFallsBackToDense) {
  const LeastSquaresSolution s = solve_min_norm(test_matrix(5, 3, 3, 1), Eigen::VectorXd::Ones(5));
  EXPECT_EQ(s.method, LeastSquaresMethod::kDenseCod);
  EXPECT_THROW(solve_min_norm(test_matrix(5, 3, 3, 1), Eigen::VectorXd::Ones(5),
                              {1e-9, LeastSquaresMethod::kSuiteSparseQR}),
               ValueError);
}
#endif

TEST(LeastSquares, ShapeMismatchIsReported) {
  EXPECT_THROW(solve_min_norm(test_matrix(5, 3, 3, 1), Eigen::VectorXd::Ones(4)), ShapeError);
}

}  // namespace
}  // namespace vqgrasp::kinematics
