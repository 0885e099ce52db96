// ConvLayer: what Conv2d and ConvTranspose2d share — a weight (OIHW or IOHW) and an optional
// bias [out], drawn with the layer's WeightInit and PyTorch's bias rule — and ConvOptions, the
// options both take.
#pragma once

#include "vqgrasp/nn/init.hpp"
#include "vqgrasp/nn/module.hpp"

namespace vqgrasp::nn {

/// Required sizes in the constructor, `with_...` setters for the rest; each setter returns the
/// derived options (CRTP), so a layer's own setters chain with these.
template <typename Derived>
struct ConvOptions {
  ConvOptions(std::int64_t in, std::int64_t out, std::int64_t kernel)
      : in_channels(in), out_channels(out), kernel_size(kernel) {}
  Derived& with_stride(std::int64_t v) { return set(stride, v); }
  Derived& with_padding(std::int64_t v) { return set(padding, v); }
  Derived& with_dilation(std::int64_t v) { return set(dilation, v); }
  Derived& with_bias(bool v) { return set(bias, v); }
  Derived& with_init(WeightInit v) { return set(init, v); }

  std::int64_t in_channels;
  std::int64_t out_channels;
  std::int64_t kernel_size;
  std::int64_t stride = 1;
  std::int64_t padding = 0;
  std::int64_t dilation = 1;
  bool bias = true;
  WeightInit init = WeightInit::kKaimingUniform;

 protected:
  template <typename T, typename V>
  Derived& set(T& field, V value) {
    field = value;
    return static_cast<Derived&>(*this);
  }
};

class ConvLayer : public Layer {
 public:
  Tensor weight() const { return weight_; }
  Tensor bias() const { return bias_; }  ///< undefined without bias

 protected:
  /// Registers "weight" of `weight_shape` and, with `bias`, "bias" [out_channels]; draws them.
  ConvLayer(const std::string& type_name, const Shape& weight_shape, std::int64_t out_channels,
            bool bias, WeightInit init, Generator& gen);
  void reset_own_parameters(Generator& gen) override;

 private:
  WeightInit init_;
  Tensor weight_;
  Tensor bias_;
};

}  // namespace vqgrasp::nn
