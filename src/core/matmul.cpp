// matmul and transpose of 2-d tensors on Eigen.
#include "vqgrasp/core/matmul.hpp"

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {

Tensor matmul(const Tensor& a, const Tensor& b) {
  profiler::Scope scope("matmul");
  if (a.dim() != 2 || b.dim() != 2 || a.size(1) != b.size(0))
    throw ShapeError("matmul: shapes " + shape_string(a.shape()) + " and " +
                     shape_string(b.shape()) + " do not multiply");
  Tensor out = Tensor::empty({a.size(0), b.size(1)});
  out.as_matrix().noalias() = a.as_matrix() * b.as_matrix();
  profiler::count_flops(2.0 * a.size(0) * a.size(1) * b.size(1));
  return autograd::record(out, "matmul", {a, b},
                          [ad = a.detach(), bd = b.detach()](const Tensor& g, const auto& need) {
                            Tensor ga, gb;
                            if (need[0]) {
                              ga = Tensor::empty(ad.shape());
                              ga.as_matrix().noalias() = g.as_matrix() * bd.as_matrix().transpose();
                            }
                            if (need[1]) {
                              gb = Tensor::empty(bd.shape());
                              gb.as_matrix().noalias() = ad.as_matrix().transpose() * g.as_matrix();
                            }
                            profiler::count_flops(2.0 * ad.size(0) * ad.size(1) * bd.size(1) *
                                                  ((need[0] ? 1 : 0) + (need[1] ? 1 : 0)));
                            return std::vector<Tensor>{ga, gb};
                          });
}

Tensor transpose(const Tensor& a) {
  if (a.dim() != 2)
    throw ShapeError("transpose: needs a 2-d tensor, got " + shape_string(a.shape()));
  Tensor out = Tensor::empty({a.size(1), a.size(0)});
  out.as_matrix() = a.as_matrix().transpose();
  return autograd::record(out, "transpose", {a}, [](const Tensor& g, const auto&) {
    return std::vector<Tensor>{transpose(g)};
  });
}

}  // namespace vqgrasp
