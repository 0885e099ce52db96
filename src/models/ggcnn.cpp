// GGCNN: layers and forward pass.
#include "vqgrasp/models/ggcnn.hpp"

#include "options_json.hpp"
#include "vqgrasp/core/elementwise.hpp"

namespace vqgrasp::models {

GGCNN::GGCNN(const GGCNNOptions& o, Generator& gen) : GraspModel("GGCNN"), options_(o) {
  const auto& f = o.filters;
  const nn::WeightInit xavier = nn::WeightInit::kXavierUniform;
  const auto conv = [&](const char* name, std::int64_t in, std::int64_t out, std::int64_t k,
                        std::int64_t stride, std::int64_t padding) {
    return register_module(name, std::make_shared<nn::Conv2d>(nn::Conv2dOptions(in, out, k)
                                                                  .with_stride(stride)
                                                                  .with_padding(padding)
                                                                  .with_init(xavier),
                                                              gen));
  };
  const auto convt = [&](const char* name, std::int64_t in, std::int64_t out, std::int64_t k,
                         std::int64_t stride, std::int64_t padding) {
    return register_module(
        name, std::make_shared<nn::ConvTranspose2d>(nn::ConvTranspose2dOptions(in, out, k)
                                                        .with_stride(stride)
                                                        .with_padding(padding)
                                                        .with_output_padding(1)
                                                        .with_init(xavier),
                                                    gen));
  };
  conv1_ = conv("conv1", o.input_channels, f[0], 9, 3, 3);
  conv2_ = conv("conv2", f[0], f[1], 5, 2, 2);
  conv3_ = conv("conv3", f[1], f[2], 3, 2, 1);
  convt1_ = convt("convt1", f[2], f[3], 3, 2, 1);
  convt2_ = convt("convt2", f[3], f[4], 5, 2, 2);
  convt3_ = convt("convt3", f[4], f[5], 9, 3, 3);
  register_heads(f[5], 2, xavier, gen);
}

grasp::NetworkMaps<Tensor> GGCNN::forward(const Tensor& x) {
  Tensor y = relu((*conv1_)(x));
  y = relu((*conv2_)(y));
  y = relu((*conv3_)(y));
  y = relu((*convt1_)(y));
  y = relu((*convt2_)(y));
  y = relu((*convt3_)(y));
  return apply_heads(y);
}

std::string GGCNN::options_json() const {
  return to_json(options_).dump();
}

}  // namespace vqgrasp::models
