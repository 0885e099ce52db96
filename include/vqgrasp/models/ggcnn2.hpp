// GGCNN2 (Morrison, Corke, Leitner 2020): a Sequential "features" of convs 11x11 and 5x5, max
// pools, two dilated 5x5 convs, and an upsampling stage back to the input size, ReLU after each
// conv; four 1x1 heads. The upsampling stage is bilinear x2 + 3x3 conv twice (the RGGCNN2 paper's
// GGCNN2, the default) or two 3x3 stride-2 transposed convs (dougsm/ggcnn's published GGCNN2,
// whose parameter names "features.N" this model shares, so its weights load). Same parameter
// count either way.
#pragma once

#include <array>

#include "vqgrasp/models/model.hpp"
#include "vqgrasp/nn/sequential.hpp"

namespace vqgrasp::models {

enum class GGCNN2Upsampling {
  kBilinear,    ///< UpsamplingBilinear2d(2) then conv 3x3 padding 1, twice
  kTransposed,  ///< ConvTranspose2d 3x3 stride 2 padding 1 output_padding 1, twice
};

struct GGCNN2Options {
  std::int64_t input_channels = 3;
  /// First convs, second convs, dilated convs, upsampling convs.
  std::array<std::int64_t, 4> filters = {16, 16, 32, 16};
  std::array<std::int64_t, 2> dilations = {2, 4};
  GGCNN2Upsampling upsampling = GGCNN2Upsampling::kBilinear;
};

class GGCNN2 : public GraspModel {
 public:
  GGCNN2(const GGCNN2Options& options, Generator& gen);
  /// x [N, C, H, W] with H, W divisible by 4 -> maps [N, 1, H, W].
  grasp::NetworkMaps<Tensor> forward(const Tensor& x) override;

  std::string name() const override { return "ggcnn2"; }
  std::string options_json() const override;
  std::int64_t input_channels() const override { return options_.input_channels; }
  const GGCNN2Options& options() const { return options_; }

 private:
  GGCNN2Options options_;
  std::shared_ptr<nn::Sequential> features_;
};

}  // namespace vqgrasp::models
