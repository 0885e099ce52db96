// Uses the installed package as a downstream project would: the build report, a tensor op with
// its gradient (vqgrasp::vqgrasp) and an orientation conversion (vqgrasp::kinematics).
#include <cmath>
#include <iostream>

#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/kinematics/orientation.hpp"
#include "vqgrasp/support/build_info.hpp"

int main() {
  std::cout << vqgrasp::describe_build();
  vqgrasp::Tensor x = vqgrasp::Tensor::ones({1, 1, 4, 4}, true);
  vqgrasp::Tensor w = vqgrasp::Tensor::ones({1, 1, 3, 3});
  vqgrasp::sum(vqgrasp::conv2d(x, w, vqgrasp::Tensor())).backward();
  const float corner_grad = x.grad().data()[0];  // the corner pixel is in 1 window of 4
  const Eigen::Matrix3d r = vqgrasp::kinematics::grasp_rotation(0.3);
  const bool ok = corner_grad == 1.0f && std::abs(r.determinant() - 1.0) < 1e-12;
  std::cout << (ok ? "consumer ok\n" : "consumer FAILED\n");
  return ok ? 0 : 1;
}
