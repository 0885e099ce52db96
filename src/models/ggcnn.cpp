// GGCNN: layers and forward pass.
#include "vqgrasp/models/ggcnn.hpp"

#include "options_json.hpp"
#include "vqgrasp/core/elementwise.hpp"
#include "vqgrasp/core/shape_ops.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {

namespace {
// The layers give back a side s only when s is a multiple of 12 (300 -> 300, but 224 -> 228).
// Another side is zero-padded to the next multiple, evenly around the image, and the maps are
// cropped back to the input, so the maps always cover the input pixel for pixel.
constexpr std::int64_t kKeptSideMultiple = 12;

struct SidePadding {
  std::int64_t before = 0, after = 0;
};

SidePadding padding_to_kept_side(std::int64_t side) {
  const std::int64_t missing = (kKeptSideMultiple - side % kKeptSideMultiple) % kKeptSideMultiple;
  return {missing / 2, missing - missing / 2};
}

Tensor crop(const Tensor& map, SidePadding rows, SidePadding cols, std::int64_t height,
            std::int64_t width) {
  if (rows.before + rows.after + cols.before + cols.after == 0) return map;
  return narrow(narrow(map, 2, rows.before, height), 3, cols.before, width);
}
}  // namespace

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
  if (x.dim() != 4) throw ShapeError("GGCNN: input must be [N, C, H, W]");
  const std::int64_t height = x.size(2), width = x.size(3);
  const SidePadding rows = padding_to_kept_side(height), cols = padding_to_kept_side(width);
  Tensor y = relu(
      (*conv1_)(zero_pad(zero_pad(x, 2, rows.before, rows.after), 3, cols.before, cols.after)));
  y = relu((*conv2_)(y));
  y = relu((*conv3_)(y));
  y = relu((*convt1_)(y));
  y = relu((*convt2_)(y));
  y = relu((*convt3_)(y));
  grasp::NetworkMaps<Tensor> maps = apply_heads(y);
  for (Tensor* map : {&maps.quality, &maps.cos2, &maps.sin2, &maps.width})
    *map = crop(*map, rows, cols, height, width);
  return maps;
}

std::string GGCNN::options_json() const {
  return to_json(options_).dump();
}

}  // namespace vqgrasp::models
