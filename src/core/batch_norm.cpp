// batch_norm2d: per-channel statistics summed in double, one pass to normalise; the backward
// reduces the output gradient per channel once and forms the three gradients from those sums.
#include "vqgrasp/core/batch_norm.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
constexpr std::int64_t kParallelMin = 65536;

// Per channel: what the forward normalised with.
struct ChannelStatistics {
  std::vector<float> mean, inverse_std;
};

void check_vector(const Tensor& t, std::int64_t C, const char* name) {
  if (t.dim() != 1 || t.size(0) != C)
    throw ShapeError(std::string("batch_norm2d: ") + name + " must have shape [" +
                     std::to_string(C) + "], got " + shape_string(t.shape()));
}

// Mean and biased variance of each channel of x [N, C, plane].
void batch_moments(const float* x, std::int64_t N, std::int64_t C, std::int64_t plane,
                   std::vector<double>& mean, std::vector<double>& variance) {
  const double count = static_cast<double>(N * plane);
#pragma omp parallel for if (N * C * plane > kParallelMin)
  for (std::int64_t c = 0; c < C; ++c) {
    double sum = 0.0;
    for (std::int64_t n = 0; n < N; ++n) {
      const float* p = x + (n * C + c) * plane;
      for (std::int64_t i = 0; i < plane; ++i) sum += p[i];
    }
    const double m = sum / count;
    double squares = 0.0;
    for (std::int64_t n = 0; n < N; ++n) {
      const float* p = x + (n * C + c) * plane;
      for (std::int64_t i = 0; i < plane; ++i) squares += (p[i] - m) * (p[i] - m);
    }
    mean[c] = m;
    variance[c] = squares / count;
  }
}
}  // namespace

Tensor batch_norm2d(const Tensor& x, const Tensor& weight, const Tensor& bias, Tensor running_mean,
                    Tensor running_var, const BatchNormOptions& o) {
  profiler::Scope scope("batch_norm2d");
  if (x.dim() != 4)
    throw ShapeError("batch_norm2d: input must be 4-d, got shape " + shape_string(x.shape()));
  const std::int64_t N = x.size(0), C = x.size(1), plane = x.size(2) * x.size(3);
  check_vector(weight, C, "weight");
  check_vector(bias, C, "bias");
  check_vector(running_mean, C, "running_mean");
  check_vector(running_var, C, "running_var");
  const std::int64_t count = N * plane;
  if (o.batch_statistics && count < 2)
    throw ValueError("batch_norm2d: batch statistics need more than one value per channel, got " +
                     shape_string(x.shape()));

  auto stats = std::make_shared<ChannelStatistics>();
  stats->mean.resize(C);
  stats->inverse_std.resize(C);
  float* rm = running_mean.data();
  float* rv = running_var.data();
  if (o.batch_statistics) {
    std::vector<double> mean(C), variance(C);
    batch_moments(x.data(), N, C, plane, mean, variance);
    const double unbiased = static_cast<double>(count) / static_cast<double>(count - 1);
    for (std::int64_t c = 0; c < C; ++c) {
      stats->mean[c] = static_cast<float>(mean[c]);
      stats->inverse_std[c] = static_cast<float>(1.0 / std::sqrt(variance[c] + o.eps));
      if (o.update_running) {
        rm[c] = (1.0f - o.momentum) * rm[c] + o.momentum * static_cast<float>(mean[c]);
        rv[c] =
            (1.0f - o.momentum) * rv[c] + o.momentum * static_cast<float>(variance[c] * unbiased);
      }
    }
  } else {
    for (std::int64_t c = 0; c < C; ++c) {
      stats->mean[c] = rm[c];
      stats->inverse_std[c] =
          static_cast<float>(1.0 / std::sqrt(static_cast<double>(rv[c]) + o.eps));
    }
  }

  Tensor out = Tensor::empty(x.shape());
  const float* px = x.data();
  const float* pw = weight.data();
  const float* pb = bias.data();
  float* po = out.data();
#pragma omp parallel for if (N * C * plane > kParallelMin)
  for (std::int64_t p = 0; p < N * C; ++p) {
    const std::int64_t c = p % C;
    const float scale = stats->inverse_std[c] * pw[c];
    const float shift = pb[c] - stats->mean[c] * scale;
    const float* in = px + p * plane;
    float* y = po + p * plane;
    for (std::int64_t i = 0; i < plane; ++i) y[i] = in[i] * scale + shift;
  }
  if (op_trace::active() && !o.batch_statistics)
    op_trace::record({"BatchNormalization",
                      {{x}, {weight}, {bias}, {running_mean}, {running_var}},
                      out,
                      {op_trace::Attribute::of_float("epsilon", o.eps)}});

  return autograd::record(
      out, "batch_norm2d", {x, weight, bias},
      [xd = x.detach(), wd = weight.detach(), stats, batch = o.batch_statistics](
          const Tensor& g, const std::vector<bool>& needed) {
        const std::int64_t N = xd.size(0), C = xd.size(1), plane = xd.size(2) * xd.size(3);
        const float* px = xd.data();
        const float* pg = g.data();
        // Per channel: the sums of g and of g * x̂.
        std::vector<double> sum_g(C), sum_gx(C);
#pragma omp parallel for if (N * C * plane > kParallelMin)
        for (std::int64_t c = 0; c < C; ++c) {
          const float m = stats->mean[c], s = stats->inverse_std[c];
          double a = 0.0, b = 0.0;
          for (std::int64_t n = 0; n < N; ++n) {
            const std::int64_t at = (n * C + c) * plane;
            for (std::int64_t i = 0; i < plane; ++i) {
              a += pg[at + i];
              b += static_cast<double>(pg[at + i]) * ((px[at + i] - m) * s);
            }
          }
          sum_g[c] = a;
          sum_gx[c] = b;
        }
        std::vector<Tensor> grads(3);
        if (needed[0]) {
          grads[0] = Tensor::empty(xd.shape());
          float* pgx = grads[0].data();
          const float* pw = wd.data();
          const double count = static_cast<double>(N * plane);
#pragma omp parallel for if (N * C * plane > kParallelMin)
          for (std::int64_t p = 0; p < N * C; ++p) {
            const std::int64_t c = p % C;
            const float m = stats->mean[c], s = stats->inverse_std[c];
            const float k = pw[c] * s;
            // Batch statistics: x̂ depends on every value of the channel through its mean and
            // variance, which removes the gradient's mean and its component along x̂.
            const float mean_g = batch ? static_cast<float>(sum_g[c] / count) : 0.0f;
            const float mean_gx = batch ? static_cast<float>(sum_gx[c] / count) : 0.0f;
            const float* in = px + p * plane;
            const float* gi = pg + p * plane;
            float* out = pgx + p * plane;
            for (std::int64_t i = 0; i < plane; ++i)
              out[i] = k * (gi[i] - mean_g - (in[i] - m) * s * mean_gx);
          }
        }
        if (needed[1]) {
          grads[1] = Tensor::empty({C});
          for (std::int64_t c = 0; c < C; ++c) grads[1].data()[c] = static_cast<float>(sum_gx[c]);
        }
        if (needed[2]) {
          grads[2] = Tensor::empty({C});
          for (std::int64_t c = 0; c < C; ++c) grads[2].data()[c] = static_cast<float>(sum_g[c]);
        }
        return grads;
      });
}

}  // namespace vqgrasp
