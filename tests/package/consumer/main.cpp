// Uses the installed package as a downstream project would, compiled with another -march than
// the library's: the build report, a tensor op with its gradient (vqgrasp::vqgrasp), and values
// with Eigen members made here and read by the library or made there and read here: a matrix
// round trip through a tensor, a least-squares solve, a pose (vqgrasp::kinematics).
#include <Eigen/SparseCore>
#include <cmath>
#include <iostream>

#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/kinematics/least_squares.hpp"
#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/kinematics/pose.hpp"
#include "vqgrasp/support/build_info.hpp"

int main() {
  namespace kin = vqgrasp::kinematics;
  std::cout << vqgrasp::describe_build();
  vqgrasp::Tensor x = vqgrasp::Tensor::ones({1, 1, 4, 4}, true);
  vqgrasp::Tensor w = vqgrasp::Tensor::ones({1, 1, 3, 3});
  vqgrasp::sum(vqgrasp::conv2d(x, w, vqgrasp::Tensor())).backward();
  const float corner_grad = x.grad().data()[0];  // the corner pixel is in 1 window of 4

  Eigen::MatrixXf m(7, 9);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = 0.5f * static_cast<float>(i);
  const bool round_trip = vqgrasp::Tensor::from_eigen(m).to_eigen() == m;

  Eigen::SparseMatrix<double> a(12, 5);
  Eigen::VectorXd truth(5), b(12);
  truth << 1, -2, 3, -4, 5;
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 5; ++c) a.insert(r, c) = (r == c ? 1.0 : 0.0) + 1.0 / (1 + r + 2 * c);
  b = a * truth;
  const kin::LeastSquaresSolution solution = kin::solve_min_norm(a, b);

  const Eigen::Matrix3d r = kin::grasp_rotation(0.3);
  const kin::Pose pose = kin::make_pose({0.5, -0.25, 0.125}, {0.0, 0.0, 0.0, 1.0});
  const bool ok = corner_grad == 1.0f && round_trip && (solution.x - truth).norm() < 1e-9 &&
                  std::abs(r.determinant() - 1.0) < 1e-12 && pose.position.x() == 0.5 &&
                  pose.rotation.isIdentity(1e-15);
  std::cout << (ok ? "consumer ok\n" : "consumer FAILED\n");
  return ok ? 0 : 1;
}
