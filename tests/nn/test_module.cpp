// Module: dotted names, counts, modes, freezing and re-initialisation of a sub-module.
#include <gtest/gtest.h>

#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/relu.hpp"
#include "vqgrasp/nn/residual_block.hpp"
#include "vqgrasp/nn/sequential.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {
namespace {

// Two stages: "stem" (a conv) and "body" (a Sequential of a ReLU and a residual stack).
class TwoStage : public Layer {
 public:
  explicit TwoStage(Generator& gen) : Layer("TwoStage") {
    stem = register_module("stem",
                           std::make_shared<Conv2d>(Conv2dOptions(2, 4, 3).with_padding(1), gen));
    body = register_module("body", std::make_shared<Sequential>());
    body->push_back(std::make_shared<ReLU>());
    body->push_back(
        std::make_shared<ResidualStack>(ResidualStackOptions{ResidualBlockOptions{4, 2}, 1}, gen));
  }
  Tensor forward(const Tensor& x) override { return (*body)((*stem)(x)); }
  std::shared_ptr<Conv2d> stem;
  std::shared_ptr<Sequential> body;
};

TEST(Module, DottedNamesInRegistrationOrder) {
  Generator gen(1);
  TwoStage m(gen);
  std::vector<std::string> names;
  for (const auto& [name, t] : m.named_parameters()) names.push_back(name);
  const std::vector<std::string> expected = {"stem.weight", "stem.bias", "body.1.0.conv1.weight",
                                             "body.1.0.conv2.weight"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(m.submodule("body.1.0.conv1").path(), "body.1.0.conv1");
  EXPECT_EQ(m.parameter_count(), 4 * 2 * 9 + 4 + 2 * 4 * 9 + 4 * 2);
  EXPECT_EQ(m.own_parameter_count(), 0);
  EXPECT_THROW(m.submodule("body.7"), ValueError);
}

TEST(Module, TrainEvalReachesDescendants) {
  Generator gen(1);
  TwoStage m(gen);
  m.eval();
  EXPECT_FALSE(m.submodule("body.1.0.conv2").is_training());
  m.train();
  EXPECT_TRUE(m.submodule("body.1.0.conv2").is_training());
}

TEST(Module, FrozenSubmoduleGetsNoGradient) {
  Generator gen(2);
  TwoStage m(gen);
  m.stem->set_frozen(true);
  const Tensor x = Tensor::uniform({1, 2, 5, 5}, -1, 1, gen);
  sum(m(x)).backward();
  EXPECT_FALSE(m.stem->weight().grad().defined());
  EXPECT_FALSE(m.stem->weight().requires_grad());
  EXPECT_TRUE(m.submodule("body.1.0.conv1").named_parameters()[0].second.grad().defined());
  m.stem->set_frozen(false);
  EXPECT_TRUE(m.stem->weight().requires_grad());
  m.zero_grad();
  for (const auto& [name, t] : m.named_parameters()) EXPECT_FALSE(t.grad().defined()) << name;
}

TEST(Module, ReinitialisingASubmoduleKeepsTheTensorsAndChangesOnlyThem) {
  Generator gen(3);
  TwoStage m(gen);
  const Tensor stem_weight = m.stem->weight();
  const std::vector<float> stem_before = stem_weight.to_vector();
  const std::vector<float> body_before = m.body->parameters()[0].to_vector();
  Generator other(99);
  m.stem->reset_parameters(other);
  EXPECT_EQ(m.stem->weight().data(), stem_weight.data());
  EXPECT_NE(m.stem->weight().to_vector(), stem_before);
  EXPECT_EQ(m.body->parameters()[0].to_vector(), body_before);
}

TEST(Module, SameSeedSameWeights) {
  Generator a(5), b(5);
  TwoStage ma(a), mb(b);
  EXPECT_EQ(ma.stem->weight().to_vector(), mb.stem->weight().to_vector());
}

}  // namespace
}  // namespace vqgrasp::nn
