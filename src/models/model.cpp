// GraspModel's shared heads and named outputs.
#include "vqgrasp/models/model.hpp"

namespace vqgrasp::models {

nn::NamedTensors GraspModel::forward_outputs(const Tensor& x) {
  grasp::NetworkMaps<Tensor> maps = forward(x);
  return {{"pos", maps.quality}, {"cos", maps.cos2}, {"sin", maps.sin2}, {"width", maps.width}};
}

void GraspModel::register_heads(std::int64_t channels, std::int64_t kernel, nn::WeightInit init,
                                Generator& gen) {
  const auto head = [&](const char* name) {
    return register_module(name, std::make_shared<nn::Conv2d>(
                                     nn::Conv2dOptions(channels, 1, kernel).with_init(init), gen));
  };
  pos_ = head("pos_output");
  cos_ = head("cos_output");
  sin_ = head("sin_output");
  width_ = head("width_output");
}

grasp::NetworkMaps<Tensor> GraspModel::apply_heads(const Tensor& features) {
  return apply_heads({features, features, features, features});
}

grasp::NetworkMaps<Tensor> GraspModel::apply_heads(const std::array<Tensor, 4>& features) {
  return {(*pos_)(features[0]), (*cos_)(features[1]), (*sin_)(features[2]), (*width_)(features[3])};
}

}  // namespace vqgrasp::models
