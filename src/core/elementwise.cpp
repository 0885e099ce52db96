// Elementwise ops: broadcasting binary maps, unary maps, and their backward functions.
#include "vqgrasp/core/elementwise.hpp"

#include <cmath>

#include "layout_twin.hpp"
#include "shape_helpers.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/core/reduce.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
// Below this many elements a parallel region costs more than it saves (these ops are
// memory-bound, and on a busy machine a barrier can wait a whole time slice).
constexpr std::int64_t kParallelMin = 1 << 20;

template <typename F>
Tensor binary_map(const Tensor& a, const Tensor& b, const char* op, F f) {
  profiler::Scope scope(op);
  const Shape out_shape = broadcast_shapes(a.shape(), b.shape(), op);
  Tensor out = Tensor::empty(out_shape);
  const float* pa = a.data();
  const float* pb = b.data();
  float* po = out.data();
  const std::int64_t n = out.numel();
  if (a.shape() == b.shape()) {
#pragma omp parallel for if (n > kParallelMin)
    for (std::int64_t i = 0; i < n; ++i) po[i] = f(pa[i], pb[i]);
  } else if (b.numel() == 1 && a.shape() == out_shape) {
    const float vb = pb[0];
#pragma omp parallel for if (n > kParallelMin)
    for (std::int64_t i = 0; i < n; ++i) po[i] = f(pa[i], vb);
  } else {
    detail::for_each_broadcast(
        out_shape, detail::broadcast_strides(a.shape(), out_shape),
        detail::broadcast_strides(b.shape(), out_shape),
        [&](std::int64_t o, std::int64_t ia, std::int64_t ib) { po[o] = f(pa[ia], pb[ib]); });
  }
  return out;
}

template <typename F>
Tensor unary_map(const Tensor& x, const char* op, F f) {
  profiler::Scope scope(op);
  Tensor out = Tensor::empty(x.shape());
  const float* px = x.data();
  float* po = out.data();
  const std::int64_t n = x.numel();
#pragma omp parallel for if (n > kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) po[i] = f(px[i]);
  return out;
}

// f over the twin of x (layout_twin.hpp) into a new tensor's twin of the same layout, so that an
// activation a oneDNN convolution left in its layout stays there; undefined where x has no twin.
// f(0) must be 0, as a layout's padding holds zeros.
template <typename F>
Tensor unary_map_twin(const Tensor& x, const char* op, F f) {
  const std::shared_ptr<const layout::Twin> twin = layout::twin_of(x);
  if (twin == nullptr) return Tensor();
  profiler::Scope scope(op);
  const std::shared_ptr<layout::Twin> out = twin->like(x.shape());
  const float* px = twin->values();
  float* po = out->values();
  const std::int64_t n = twin->floats();
#pragma omp parallel for if (n > kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) po[i] = f(px[i]);
  return layout::deferred(x.shape(), out);
}

// f over the twins of a and b where both have one of the same layout, as unary_map_twin (f(0, 0)
// must be 0); undefined otherwise.
template <typename F>
Tensor binary_map_twin(const Tensor& a, const Tensor& b, const char* op, F f) {
  const std::shared_ptr<const layout::Twin> ta = layout::twin_of(a);
  const std::shared_ptr<const layout::Twin> tb = layout::twin_of(b);
  if (ta == nullptr || tb == nullptr || a.shape() != b.shape() || !ta->same_layout(*tb))
    return Tensor();
  profiler::Scope scope(op);
  const std::shared_ptr<layout::Twin> out = ta->like(a.shape());
  const float* pa = ta->values();
  const float* pb = tb->values();
  float* po = out->values();
  const std::int64_t n = ta->floats();
#pragma omp parallel for if (n > kParallelMin)
  for (std::int64_t i = 0; i < n; ++i) po[i] = f(pa[i], pb[i]);
  return layout::deferred(a.shape(), out);
}

// g * f(saved) over twins of one layout, as binary_map_twin.
template <typename F>
Tensor grad_map_twin(const Tensor& g, const Tensor& saved, F f) {
  return binary_map_twin(g, saved, "backward", [f](float gv, float s) { return gv * f(s); });
}

// Elementwise g * f(x, y) for the backward of unary ops that need their input or output.
template <typename F>
Tensor grad_map(const Tensor& g, const Tensor& saved, F f) {
  return binary_map(g, saved, "backward", [f](float gv, float s) { return gv * f(s); });
}
}  // namespace

Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op) {
  const std::size_t rank = std::max(a.size(), b.size());
  Shape out(rank);
  for (std::size_t k = 0; k < rank; ++k) {
    const std::int64_t da = k < a.size() ? a[a.size() - 1 - k] : 1;
    const std::int64_t db = k < b.size() ? b[b.size() - 1 - k] : 1;
    if (da != db && da != 1 && db != 1)
      throw ShapeError(std::string(op) + ": shapes " + shape_string(a) + " and " + shape_string(b) +
                       " do not broadcast");
    out[rank - 1 - k] = da == 1 ? db : da;
  }
  return out;
}

// On twins where both have one of the same layout (a residual block's sum, gradients summed).
Tensor add(const Tensor& a, const Tensor& b) {
  const auto f = [](float x, float y) { return x + y; };
  Tensor out = binary_map_twin(a, b, "add", f);
  if (!out.defined()) out = binary_map(a, b, "add", f);
  if (op_trace::active()) op_trace::record({"Add", {{a}, {b}}, out, {}});
  return autograd::record(out, "add", {a, b},
                          [sa = a.shape(), sb = b.shape()](const Tensor& g, const auto& need) {
                            return std::vector<Tensor>{need[0] ? sum_to(g, sa) : Tensor(),
                                                       need[1] ? sum_to(g, sb) : Tensor()};
                          });
}

Tensor sub(const Tensor& a, const Tensor& b) {
  Tensor out = binary_map(a, b, "sub", [](float x, float y) { return x - y; });
  return autograd::record(out, "sub", {a, b},
                          [sa = a.shape(), sb = b.shape()](const Tensor& g, const auto& need) {
                            return std::vector<Tensor>{need[0] ? sum_to(g, sa) : Tensor(),
                                                       need[1] ? sum_to(neg(g), sb) : Tensor()};
                          });
}

Tensor mul(const Tensor& a, const Tensor& b) {
  Tensor out = binary_map(a, b, "mul", [](float x, float y) { return x * y; });
  return autograd::record(
      out, "mul", {a, b}, [ad = a.detach(), bd = b.detach()](const Tensor& g, const auto& need) {
        return std::vector<Tensor>{need[0] ? sum_to(mul(g, bd), ad.shape()) : Tensor(),
                                   need[1] ? sum_to(mul(g, ad), bd.shape()) : Tensor()};
      });
}

Tensor div(const Tensor& a, const Tensor& b) {
  Tensor out = binary_map(a, b, "div", [](float x, float y) { return x / y; });
  return autograd::record(
      out, "div", {a, b},
      [ad = a.detach(), bd = b.detach(), od = out.detach()](const Tensor& g, const auto& need) {
        Tensor ga, gb;
        if (need[0]) ga = sum_to(div(g, bd), ad.shape());
        if (need[1]) gb = sum_to(neg(div(mul(g, od), bd)), bd.shape());
        return std::vector<Tensor>{ga, gb};
      });
}

Tensor add(const Tensor& a, float b) {
  Tensor out = unary_map(a, "add", [b](float x) { return x + b; });
  return autograd::record(out, "add", {a},
                          [](const Tensor& g, const auto&) { return std::vector<Tensor>{g}; });
}

Tensor mul(const Tensor& a, float b) {
  Tensor out = unary_map(a, "mul", [b](float x) { return x * b; });
  return autograd::record(out, "mul", {a}, [b](const Tensor& g, const auto&) {
    return std::vector<Tensor>{mul(g, b)};
  });
}

Tensor neg(const Tensor& x) {
  Tensor out = unary_map(x, "neg", [](float v) { return -v; });
  return autograd::record(out, "neg", {x},
                          [](const Tensor& g, const auto&) { return std::vector<Tensor>{neg(g)}; });
}

// On a twin where x has one (ReLU maps 0 to 0), and so its backward where the gradient has one
// of the same layout.
Tensor relu(const Tensor& x) {
  const auto f = [](float v) { return v > 0.0f ? v : 0.0f; };
  Tensor out = unary_map_twin(x, "relu", f);
  if (!out.defined()) out = unary_map(x, "relu", f);
  if (op_trace::active()) op_trace::record({"Relu", {{x}}, out, {}});
  return autograd::record(out, "relu", {x}, [od = out.detach()](const Tensor& g, const auto&) {
    const auto step = [](float y) { return y > 0.0f ? 1.0f : 0.0f; };
    Tensor grad = grad_map_twin(g, od, step);
    return std::vector<Tensor>{grad.defined() ? grad : grad_map(g, od, step)};
  });
}

Tensor sigmoid(const Tensor& x) {
  Tensor out = unary_map(x, "sigmoid", [](float v) { return 1.0f / (1.0f + std::exp(-v)); });
  return autograd::record(out, "sigmoid", {x}, [od = out.detach()](const Tensor& g, const auto&) {
    return std::vector<Tensor>{grad_map(g, od, [](float y) { return y * (1.0f - y); })};
  });
}

Tensor tanh(const Tensor& x) {
  Tensor out = unary_map(x, "tanh", [](float v) { return std::tanh(v); });
  return autograd::record(out, "tanh", {x}, [od = out.detach()](const Tensor& g, const auto&) {
    return std::vector<Tensor>{grad_map(g, od, [](float y) { return 1.0f - y * y; })};
  });
}

Tensor exp(const Tensor& x) {
  Tensor out = unary_map(x, "exp", [](float v) { return std::exp(v); });
  return autograd::record(out, "exp", {x}, [od = out.detach()](const Tensor& g, const auto&) {
    return std::vector<Tensor>{mul(g, od)};
  });
}

Tensor log(const Tensor& x) {
  Tensor out = unary_map(x, "log", [](float v) { return std::log(v); });
  return autograd::record(out, "log", {x}, [xd = x.detach()](const Tensor& g, const auto&) {
    return std::vector<Tensor>{div(g, xd)};
  });
}

Tensor square(const Tensor& x) {
  Tensor out = unary_map(x, "square", [](float v) { return v * v; });
  return autograd::record(out, "square", {x}, [xd = x.detach()](const Tensor& g, const auto&) {
    return std::vector<Tensor>{grad_map(g, xd, [](float v) { return 2.0f * v; })};
  });
}

Tensor pow(const Tensor& x, float exponent) {
  Tensor out = unary_map(x, "pow", [exponent](float v) { return std::pow(v, exponent); });
  return autograd::record(
      out, "pow", {x}, [xd = x.detach(), exponent](const Tensor& g, const auto&) {
        return std::vector<Tensor>{grad_map(
            g, xd, [exponent](float v) { return exponent * std::pow(v, exponent - 1.0f); })};
      });
}

void add_(Tensor a, const Tensor& b) {
  if (autograd::grad_enabled() && a.requires_grad())
    throw Error("add_: in-place update of a tensor that requires grad (use a NoGradGuard)");
  if (broadcast_shapes(a.shape(), b.shape(), "add_") != a.shape())
    throw ShapeError("add_: shape " + shape_string(b.shape()) + " does not broadcast to " +
                     shape_string(a.shape()));
  float* pa = a.data();
  const float* pb = b.data();
  if (a.shape() == b.shape()) {
    const std::int64_t n = a.numel();
#pragma omp parallel for if (n > kParallelMin)
    for (std::int64_t i = 0; i < n; ++i) pa[i] += pb[i];
    return;
  }
  detail::for_each_broadcast(
      a.shape(), detail::broadcast_strides(a.shape(), a.shape()),
      detail::broadcast_strides(b.shape(), a.shape()),
      [&](std::int64_t o, std::int64_t, std::int64_t ib) { pa[o] += pb[ib]; });
}

}  // namespace vqgrasp
