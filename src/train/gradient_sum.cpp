// The gradient and figure sum of a data-parallel step, over one flat buffer.
#include "vqgrasp/train/gradient_sum.hpp"

#include <algorithm>
#include <chrono>

namespace vqgrasp::train {

double sum_gradients(const nn::NamedTensors& parameters, std::vector<float>& figures,
                     const Communicator& ranks) {
  if (ranks.size() == 1) return 0.0;
  const auto start = std::chrono::steady_clock::now();
  // [every parameter's gradient | per parameter, the ranks that have one | the figures]
  std::size_t values = 0;
  for (const auto& entry : parameters) values += static_cast<std::size_t>(entry.second.numel());
  std::vector<float> buffer(values + parameters.size() + figures.size(), 0.0f);
  float* gradients = buffer.data();
  float* present = buffer.data() + values;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const Tensor grad = parameters[i].second.grad();
    if (grad.defined()) {
      std::copy(grad.data(), grad.data() + grad.numel(), gradients);
      present[i] = 1.0f;
    }
    gradients += parameters[i].second.numel();
  }
  std::copy(figures.begin(), figures.end(), present + parameters.size());
  ranks.sum(buffer.data(), buffer.size());
  std::copy(present + parameters.size(), buffer.data() + buffer.size(), figures.begin());
  gradients = buffer.data();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    Tensor p = parameters[i].second;
    const auto n = static_cast<std::ptrdiff_t>(p.numel());
    p.zero_grad();
    if (present[i] > 0)  // a leaf's backward sets its (cleared) gradient to exactly this
      p.backward(Tensor::from_vector(p.shape(), std::vector<float>(gradients, gradients + n)));
    gradients += n;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace vqgrasp::train
