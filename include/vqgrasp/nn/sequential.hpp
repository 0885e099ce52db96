// Sequential: layers applied in order, named "0", "1", ... as torch.nn.Sequential names them.
#pragma once

#include <memory>
#include <vector>

#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

class Sequential : public Layer {
 public:
  Sequential() : Layer("Sequential") {}
  /// Appends `layer` under the next index; returns *this for chaining.
  Sequential& push_back(std::shared_ptr<Layer> layer);
  Tensor forward(const Tensor& x) override;

  std::size_t size() const { return layers_.size(); }
  Layer& at(std::size_t i) const { return *layers_.at(i); }

 private:
  std::vector<std::shared_ptr<Layer>> layers_;
};

}  // namespace vqgrasp::nn
