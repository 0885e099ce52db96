// Weight initialisation with PyTorch's distributions (torch.nn.init), in place, drawing from a
// vqgrasp Generator. Fans follow torch.nn.init._calculate_fan_in_and_fan_out: for a weight of
// shape [a, b, k...], fan_in = b * prod(k) and fan_out = a * prod(k) (so for a ConvTranspose
// weight [in, out, kh, kw] fan_in counts the output channels, exactly as PyTorch does).
#pragma once

#include <cstdint>

#include "vqgrasp/core/tensor.hpp"

namespace vqgrasp {
class Generator;
}

namespace vqgrasp::nn {

/// How a convolution draws its weights (biases are always bias_uniform).
enum class WeightInit {
  kKaimingUniform,  ///< PyTorch's default for Conv2d and ConvTranspose2d
  kXavierUniform,   ///< what GGCNN and GGCNN2 use
};

}  // namespace vqgrasp::nn

namespace vqgrasp::nn::init {

struct Fans {
  std::int64_t fan_in = 0;
  std::int64_t fan_out = 0;
};

/// Requires a weight with at least 2 dims.
Fans compute_fans(const Shape& weight_shape);

/// Uniform in [low, high), in place.
void uniform(Tensor& t, float low, float high, Generator& gen);
/// Normal(mean, stddev), in place.
void normal(Tensor& t, float mean, float stddev, Generator& gen);
void zeros(Tensor& t);

/// kaiming_uniform_(w, a, mode fan_in, leaky_relu): bound = sqrt(2 / (1 + a^2)) * sqrt(3 /
/// fan_in). The default a = sqrt(5) is what Conv2d.reset_parameters uses (bound 1/sqrt(fan_in)).
void kaiming_uniform(Tensor& weight, Generator& gen, double a = 2.23606797749979);
/// xavier_uniform_(w, gain): bound = gain * sqrt(6 / (fan_in + fan_out)).
void xavier_uniform(Tensor& weight, Generator& gen, double gain = 1.0);
/// A bias as Conv2d initialises it: uniform ±1/sqrt(fan_in) of its layer's weight.
void bias_uniform(Tensor& bias, const Shape& weight_shape, Generator& gen);
/// kaiming_uniform (a = sqrt(5)) or xavier_uniform (gain 1), as `scheme` says.
void init_weight(Tensor& weight, WeightInit scheme, Generator& gen);

}  // namespace vqgrasp::nn::init
