// Dropout layer, as torch.nn.Dropout: in training each element is zeroed with probability p and
// the rest scaled by 1 / (1 - p); in evaluation (or frozen) it passes its input through. The
// masks come from the layer's own generator, seeded from the one it was built with.
#pragma once

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

class Dropout : public Layer {
 public:
  /// ValueError for p outside [0, 1].
  Dropout(float p, Generator& gen);
  Tensor forward(const Tensor& x) override;
  float probability() const { return p_; }

 private:
  float p_;
  Generator masks_;
};

}  // namespace vqgrasp::nn
