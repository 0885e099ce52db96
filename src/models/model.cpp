// GraspModel's shared heads and named outputs.
#include "vqgrasp/models/model.hpp"

#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/core/op_trace.hpp"
#include "vqgrasp/core/shape_ops.hpp"
#include "vqgrasp/nn/trace.hpp"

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
  // The four heads as one convolution with four output channels: one pass over the features
  // (one column buffer, one input gradient) instead of four. An ONNX export traces the four
  // heads' own convolutions, which compute the same.
  if (op_trace::active()) return apply_heads({features, features, features, features});
  const Tensor weight =
      concat({pos_->weight(), cos_->weight(), sin_->weight(), width_->weight()}, 0);
  const Tensor bias = concat({pos_->bias(), cos_->bias(), sin_->bias(), width_->bias()}, 0);
  const nn::Conv2dOptions& o = pos_->options();
  const Tensor maps = conv2d(features, weight, bias, {o.stride, o.padding, o.dilation});
  grasp::NetworkMaps<Tensor> out{narrow(maps, 1, 0, 1), narrow(maps, 1, 1, 1),
                                 narrow(maps, 1, 2, 1), narrow(maps, 1, 3, 1)};
  // A model summary still sees each head's call.
  nn::trace_output(*pos_, out.quality);
  nn::trace_output(*cos_, out.cos2);
  nn::trace_output(*sin_, out.sin2);
  nn::trace_output(*width_, out.width);
  return out;
}

grasp::NetworkMaps<Tensor> GraspModel::apply_heads(const std::array<Tensor, 4>& features) {
  return {(*pos_)(features[0]), (*cos_)(features[1]), (*sin_)(features[2]), (*width_)(features[3])};
}

}  // namespace vqgrasp::models
