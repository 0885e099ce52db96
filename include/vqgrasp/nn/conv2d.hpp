// Conv2d layer, as torch.nn.Conv2d (groups 1, zero padding): weight [out, in, k, k], bias [out].
#pragma once

#include "vqgrasp/nn/init.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

struct Conv2dOptions {
  Conv2dOptions(std::int64_t in, std::int64_t out, std::int64_t kernel)
      : in_channels(in), out_channels(out), kernel_size(kernel) {}
  Conv2dOptions& with_stride(std::int64_t v) {
    stride = v;
    return *this;
  }
  Conv2dOptions& with_padding(std::int64_t v) {
    padding = v;
    return *this;
  }
  Conv2dOptions& with_dilation(std::int64_t v) {
    dilation = v;
    return *this;
  }
  Conv2dOptions& with_bias(bool v) {
    bias = v;
    return *this;
  }
  Conv2dOptions& with_init(WeightInit v) {
    init = v;
    return *this;
  }

  std::int64_t in_channels;
  std::int64_t out_channels;
  std::int64_t kernel_size;
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t dilation = 1;
  bool bias = true;
  WeightInit init = WeightInit::kKaimingUniform;
};

class Conv2d : public Layer {
 public:
  /// Draws the initial weights from `gen`.
  Conv2d(const Conv2dOptions& options, Generator& gen);
  /// x [N, in, H, W] -> [N, out, Ho, Wo].
  Tensor forward(const Tensor& x) override;

  const Conv2dOptions& options() const { return options_; }
  Tensor weight() const { return weight_; }
  Tensor bias() const { return bias_; }  ///< undefined without bias

 protected:
  void reset_own_parameters(Generator& gen) override;

 private:
  Conv2dOptions options_;
  Tensor weight_;
  Tensor bias_;
  Tensor no_bias_;  ///< zeros standing in for a missing bias (see the .cpp)
};

}  // namespace vqgrasp::nn
