// GGCNN2: the "features" Sequential and the heads.
#include "vqgrasp/models/ggcnn2.hpp"

#include "options_json.hpp"
#include "vqgrasp/nn/conv_transpose2d.hpp"
#include "vqgrasp/nn/max_pool2d.hpp"
#include "vqgrasp/nn/relu.hpp"
#include "vqgrasp/nn/upsampling_bilinear2d.hpp"

namespace vqgrasp::models {

GGCNN2::GGCNN2(const GGCNN2Options& o, Generator& gen) : GraspModel("GGCNN2"), options_(o) {
  const auto& f = o.filters;
  const nn::WeightInit xavier = nn::WeightInit::kXavierUniform;
  features_ = register_module("features", std::make_shared<nn::Sequential>());
  nn::Sequential& s = *features_;
  const auto conv_relu = [&](std::int64_t in, std::int64_t out, std::int64_t k,
                             std::int64_t dilation) {
    s.push_back(std::make_shared<nn::Conv2d>(nn::Conv2dOptions(in, out, k)
                                                 .with_padding(k / 2 * dilation)
                                                 .with_dilation(dilation)
                                                 .with_init(xavier),
                                             gen));
    s.push_back(std::make_shared<nn::ReLU>());
  };
  const auto upsample_relu = [&](std::int64_t in, std::int64_t out) {
    if (o.upsampling == GGCNN2Upsampling::kBilinear) {
      s.push_back(std::make_shared<nn::UpsamplingBilinear2d>(2.0));
      conv_relu(in, out, 3, 1);
    } else {
      s.push_back(std::make_shared<nn::ConvTranspose2d>(nn::ConvTranspose2dOptions(in, out, 3)
                                                            .with_stride(2)
                                                            .with_padding(1)
                                                            .with_output_padding(1)
                                                            .with_init(xavier),
                                                        gen));
      s.push_back(std::make_shared<nn::ReLU>());
    }
  };
  conv_relu(o.input_channels, f[0], 11, 1);
  conv_relu(f[0], f[0], 5, 1);
  s.push_back(std::make_shared<nn::MaxPool2d>());
  conv_relu(f[0], f[1], 5, 1);
  conv_relu(f[1], f[1], 5, 1);
  s.push_back(std::make_shared<nn::MaxPool2d>());
  conv_relu(f[1], f[2], 5, o.dilations[0]);
  conv_relu(f[2], f[2], 5, o.dilations[1]);
  upsample_relu(f[2], f[3]);
  upsample_relu(f[3], f[3]);
  register_heads(f[3], 1, xavier, gen);
}

grasp::NetworkMaps<Tensor> GGCNN2::forward(const Tensor& x) {
  return apply_heads((*features_)(x));
}

std::string GGCNN2::options_json() const {
  return to_json(options_).dump();
}

}  // namespace vqgrasp::models
