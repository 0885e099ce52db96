// GR-ConvNet3: its residual block and the network.
#include "vqgrasp/models/grconvnet3.hpp"

#include <string>

#include "options_json.hpp"
#include "vqgrasp/core/elementwise.hpp"

namespace vqgrasp::models {
namespace {
constexpr nn::WeightInit kXavier = nn::WeightInit::kXavierUniform;

// skumra's ResidualBlock: x + bn2(conv2(relu(bn1(conv1(x))))), 3x3 convs with padding 1.
class ResidualBlock : public nn::Layer {
 public:
  ResidualBlock(std::int64_t channels, Generator& gen) : Layer("ResidualBlock") {
    const auto conv = [&](const char* name) {
      return register_module(
          name,
          std::make_shared<nn::Conv2d>(
              nn::Conv2dOptions(channels, channels, 3).with_padding(1).with_init(kXavier), gen));
    };
    conv1_ = conv("conv1");
    bn1_ =
        register_module("bn1", std::make_shared<nn::BatchNorm2d>(nn::BatchNorm2dOptions(channels)));
    conv2_ = conv("conv2");
    bn2_ =
        register_module("bn2", std::make_shared<nn::BatchNorm2d>(nn::BatchNorm2dOptions(channels)));
  }

  Tensor forward(const Tensor& x) override {
    return (*bn2_)((*conv2_)(relu((*bn1_)((*conv1_)(x))))) + x;
  }

 private:
  std::shared_ptr<nn::Conv2d> conv1_, conv2_;
  std::shared_ptr<nn::BatchNorm2d> bn1_, bn2_;
};
}  // namespace

GRConvNet3::GRConvNet3(const GRConvNet3Options& o, Generator& gen)
    : GraspModel("GRConvNet3"), options_(o) {
  const std::int64_t c = o.channels;
  const auto conv = [&](const char* name, std::int64_t in, std::int64_t out, std::int64_t k,
                        std::int64_t stride, std::int64_t padding) {
    return register_module(name, std::make_shared<nn::Conv2d>(nn::Conv2dOptions(in, out, k)
                                                                  .with_stride(stride)
                                                                  .with_padding(padding)
                                                                  .with_init(kXavier),
                                                              gen));
  };
  const auto convt = [&](const char* name, std::int64_t in, std::int64_t out, std::int64_t k,
                         std::int64_t stride, std::int64_t padding, std::int64_t output_padding) {
    return register_module(
        name, std::make_shared<nn::ConvTranspose2d>(nn::ConvTranspose2dOptions(in, out, k)
                                                        .with_stride(stride)
                                                        .with_padding(padding)
                                                        .with_output_padding(output_padding)
                                                        .with_init(kXavier),
                                                    gen));
  };
  const auto bn = [&](const char* name, std::int64_t channels) {
    return register_module(name,
                           std::make_shared<nn::BatchNorm2d>(nn::BatchNorm2dOptions(channels)));
  };
  conv1_ = conv("conv1", o.input_channels, c, 9, 1, 4);
  bn1_ = bn("bn1", c);
  conv2_ = conv("conv2", c, 2 * c, 4, 2, 1);
  bn2_ = bn("bn2", 2 * c);
  conv3_ = conv("conv3", 2 * c, 4 * c, 4, 2, 1);
  bn3_ = bn("bn3", 4 * c);
  for (int i = 1; i <= 5; ++i)
    residual_.push_back(
        register_module("res" + std::to_string(i), std::make_shared<ResidualBlock>(4 * c, gen)));
  conv4_ = convt("conv4", 4 * c, 2 * c, 4, 2, 1, 1);
  bn4_ = bn("bn4", 2 * c);
  conv5_ = convt("conv5", 2 * c, c, 4, 2, 2, 1);
  bn5_ = bn("bn5", c);
  conv6_ = convt("conv6", c, c, 9, 1, 4, 0);
  register_heads(c, 2, kXavier, gen);
  const char* names[4] = {"dropout_pos", "dropout_cos", "dropout_sin", "dropout_wid"};
  for (std::size_t i = 0; i < dropout_.size(); ++i)
    dropout_[i] = register_module(
        names[i], std::make_shared<nn::Dropout>(static_cast<float>(o.dropout), gen));
}

grasp::NetworkMaps<Tensor> GRConvNet3::forward(const Tensor& input) {
  Tensor x = relu((*bn1_)((*conv1_)(input)));
  x = relu((*bn2_)((*conv2_)(x)));
  x = relu((*bn3_)((*conv3_)(x)));
  for (auto& block : residual_) x = (*block)(x);
  x = relu((*bn4_)((*conv4_)(x)));
  x = relu((*bn5_)((*conv5_)(x)));
  x = (*conv6_)(x);
  return apply_heads({(*dropout_[0])(x), (*dropout_[1])(x), (*dropout_[2])(x), (*dropout_[3])(x)});
}

std::string GRConvNet3::options_json() const {
  return to_json(options_).dump();
}

}  // namespace vqgrasp::models
