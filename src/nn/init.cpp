// PyTorch's initialisation distributions (torch.nn.init) over a vqgrasp Generator.
#include "vqgrasp/nn/init.hpp"

#include <cmath>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn::init {

Fans compute_fans(const Shape& s) {
  if (s.size() < 2)
    throw ShapeError("init: fan in and fan out need a weight with >= 2 dims, not " +
                     shape_string(s));
  std::int64_t receptive = 1;
  for (std::size_t d = 2; d < s.size(); ++d) receptive *= s[d];
  return {s[1] * receptive, s[0] * receptive};
}

void uniform(Tensor& t, float low, float high, Generator& gen) {
  float* p = t.data();
  for (std::int64_t i = 0; i < t.numel(); ++i) p[i] = gen.uniform(low, high);
}

void normal(Tensor& t, float mean, float stddev, Generator& gen) {
  float* p = t.data();
  for (std::int64_t i = 0; i < t.numel(); ++i)
    p[i] = static_cast<float>(mean + stddev * gen.normal());
}

void zeros(Tensor& t) {
  float* p = t.data();
  for (std::int64_t i = 0; i < t.numel(); ++i) p[i] = 0.0f;
}

void kaiming_uniform(Tensor& weight, Generator& gen, double a) {
  const double gain = std::sqrt(2.0 / (1.0 + a * a));
  const double bound = gain * std::sqrt(3.0 / compute_fans(weight.shape()).fan_in);
  uniform(weight, static_cast<float>(-bound), static_cast<float>(bound), gen);
}

void xavier_uniform(Tensor& weight, Generator& gen, double gain) {
  const Fans f = compute_fans(weight.shape());
  const double bound = gain * std::sqrt(6.0 / static_cast<double>(f.fan_in + f.fan_out));
  uniform(weight, static_cast<float>(-bound), static_cast<float>(bound), gen);
}

void bias_uniform(Tensor& bias, const Shape& weight_shape, Generator& gen) {
  const std::int64_t fan_in = compute_fans(weight_shape).fan_in;
  const double bound = fan_in > 0 ? 1.0 / std::sqrt(static_cast<double>(fan_in)) : 0.0;
  uniform(bias, static_cast<float>(-bound), static_cast<float>(bound), gen);
}

void init_weight(Tensor& weight, WeightInit scheme, Generator& gen) {
  if (scheme == WeightInit::kXavierUniform)
    xavier_uniform(weight, gen);
  else
    kaiming_uniform(weight, gen);
}

}  // namespace vqgrasp::nn::init
