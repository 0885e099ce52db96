// Naive convolution kernels: the definition of ConvGeometry written out as loops.
#include <vector>

#include "conv_kernels.hpp"

namespace vqgrasp::kernels::reference {
namespace {
// Calls f(n, o, y, x, c, i, j, image_index) for every in-bounds tap.
template <typename F>
void for_each_tap(const ConvGeometry& g, F&& f) {
  for (std::int64_t n = 0; n < g.batch; ++n)
    for (std::int64_t o = 0; o < g.column_channels; ++o)
      for (std::int64_t y = 0; y < g.column_height; ++y)
        for (std::int64_t x = 0; x < g.column_width; ++x)
          for (std::int64_t c = 0; c < g.image_channels; ++c)
            for (std::int64_t i = 0; i < g.kernel_height; ++i)
              for (std::int64_t j = 0; j < g.kernel_width; ++j) {
                const std::int64_t iy = y * g.stride - g.padding + i * g.dilation;
                const std::int64_t ix = x * g.stride - g.padding + j * g.dilation;
                if (iy < 0 || iy >= g.image_height || ix < 0 || ix >= g.image_width) continue;
                const std::int64_t column_index =
                    ((n * g.column_channels + o) * g.column_height + y) * g.column_width + x;
                const std::int64_t image_index =
                    ((n * g.image_channels + c) * g.image_height + iy) * g.image_width + ix;
                const std::int64_t weight_index =
                    ((o * g.image_channels + c) * g.kernel_height + i) * g.kernel_width + j;
                f(column_index, image_index, weight_index);
              }
}
}  // namespace

void forward(const ConvGeometry& g, const float* image, const float* weight, const float* bias,
             float* columns) {
  std::vector<double> acc(static_cast<std::size_t>(g.batch * g.column_channels * g.column_plane()));
  for_each_tap(g, [&](std::int64_t ci, std::int64_t ii, std::int64_t wi) {
    acc[static_cast<std::size_t>(ci)] += static_cast<double>(weight[wi]) * image[ii];
  });
  for (std::size_t k = 0; k < acc.size(); ++k) {
    const std::int64_t o = static_cast<std::int64_t>(k) / g.column_plane() % g.column_channels;
    columns[k] = static_cast<float>(acc[k] + (bias != nullptr ? bias[o] : 0.0f));
  }
}

void backward_image(const ConvGeometry& g, const float* column_grad, const float* weight,
                    float* image_grad) {
  std::vector<double> acc(static_cast<std::size_t>(g.batch * g.image_size()));
  for_each_tap(g, [&](std::int64_t ci, std::int64_t ii, std::int64_t wi) {
    acc[static_cast<std::size_t>(ii)] += static_cast<double>(weight[wi]) * column_grad[ci];
  });
  for (std::size_t k = 0; k < acc.size(); ++k) image_grad[k] = static_cast<float>(acc[k]);
}

void backward_weight(const ConvGeometry& g, const float* image, const float* column_grad,
                     float* weight_grad) {
  std::vector<double> acc(static_cast<std::size_t>(g.column_channels * g.patch_size()));
  for_each_tap(g, [&](std::int64_t ci, std::int64_t ii, std::int64_t wi) {
    acc[static_cast<std::size_t>(wi)] += static_cast<double>(image[ii]) * column_grad[ci];
  });
  for (std::size_t k = 0; k < acc.size(); ++k) weight_grad[k] = static_cast<float>(acc[k]);
}

}  // namespace vqgrasp::kernels::reference
