// ConvTranspose2d layer, as torch.nn.ConvTranspose2d (groups 1): weight [in, out, k, k] (IOHW),
// bias [out]; output size (H - 1) s - 2p + d (k - 1) + output_padding + 1.
#pragma once

#include "vqgrasp/nn/init.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

struct ConvTranspose2dOptions {
  ConvTranspose2dOptions(std::int64_t in, std::int64_t out, std::int64_t kernel)
      : in_channels(in), out_channels(out), kernel_size(kernel) {}
  ConvTranspose2dOptions& with_stride(std::int64_t v) {
    stride = v;
    return *this;
  }
  ConvTranspose2dOptions& with_padding(std::int64_t v) {
    padding = v;
    return *this;
  }
  ConvTranspose2dOptions& with_output_padding(std::int64_t v) {
    output_padding = v;
    return *this;
  }
  ConvTranspose2dOptions& with_dilation(std::int64_t v) {
    dilation = v;
    return *this;
  }
  ConvTranspose2dOptions& with_bias(bool v) {
    bias = v;
    return *this;
  }
  ConvTranspose2dOptions& with_init(WeightInit v) {
    init = v;
    return *this;
  }

  std::int64_t in_channels;
  std::int64_t out_channels;
  std::int64_t kernel_size;
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t output_padding = 0;
  std::int64_t dilation = 1;
  bool bias = true;
  WeightInit init = WeightInit::kKaimingUniform;
};

class ConvTranspose2d : public Layer {
 public:
  ConvTranspose2d(const ConvTranspose2dOptions& options, Generator& gen);
  /// x [N, in, H, W] -> [N, out, Ho, Wo].
  Tensor forward(const Tensor& x) override;

  const ConvTranspose2dOptions& options() const { return options_; }
  Tensor weight() const { return weight_; }
  Tensor bias() const { return bias_; }

 protected:
  void reset_own_parameters(Generator& gen) override;

 private:
  ConvTranspose2dOptions options_;
  Tensor weight_;
  Tensor bias_;
  Tensor no_bias_;  ///< zeros standing in for a missing bias (see the .cpp)
};

}  // namespace vqgrasp::nn
