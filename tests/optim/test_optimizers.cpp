// Adam and SGD against PyTorch: 5 steps on a small conv model (fixtures adam_case, sgd_case,
// sgd_nesterov_case), parameters compared after every step within 1e-5; plus state handling.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "nn/pytorch_fixture.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/conv2d.hpp"
#include "vqgrasp/nn/relu.hpp"
#include "vqgrasp/nn/sequential.hpp"
#include "vqgrasp/nn/state_dict.hpp"
#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/optim/sgd.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::optim {
namespace {
using testing::expect_allclose;
using testing::fixture_tensor;

// Sequential(Conv2d(2, 3, 3, padding 1), ReLU, Conv2d(3, 1, 3)), as the fixture's model.
std::shared_ptr<nn::Sequential> small_conv_model() {
  Generator gen(0);
  auto model = std::make_shared<nn::Sequential>();
  model->push_back(std::make_shared<nn::Conv2d>(nn::Conv2dOptions(2, 3, 3).with_padding(1), gen));
  model->push_back(std::make_shared<nn::ReLU>());
  model->push_back(std::make_shared<nn::Conv2d>(nn::Conv2dOptions(3, 1, 3), gen));
  return model;
}

// Replays the fixture's 5 steps with `optimiser` over `model`, comparing after each step.
void replay(const std::string& fixture, nn::Sequential& model, Optimizer& optimiser) {
  const io::SafetensorsContents f = testing::load_model_fixture(fixture);
  nn::load_state(model, nn::strip_prefix(f.tensors, "initial."), fixture);
  const Tensor x = fixture_tensor(f, "input"), target = fixture_tensor(f, "target");
  for (int step = 1; step <= 5; ++step) {
    optimiser.zero_grad();
    const Tensor loss = mse_loss(model(x), target);
    expect_allclose(reshape(loss, {1}), fixture_tensor(f, "loss." + std::to_string(step)),
                    fixture + " loss " + std::to_string(step), 0.0, 1e-5);
    loss.backward();
    optimiser.step();
    for (const auto& [name, p] : model.named_parameters())
      expect_allclose(p, fixture_tensor(f, "step" + std::to_string(step) + "." + name),
                      fixture + " step " + std::to_string(step) + " " + name, 0.0, 1e-5);
  }
}

TEST(Adam, MatchesPyTorchForFiveSteps) {
  auto model = small_conv_model();
  Adam adam(model->named_parameters(), AdamOptions{1e-2, 0.9, 0.999, 1e-8, 1e-2});
  replay("adam_case", *model, adam);
  EXPECT_EQ(adam.state().size(), 4u * 3u);
  EXPECT_EQ(adam.state()[2].first, "0.weight.step");
  EXPECT_EQ(adam.state()[2].second.item(), 5.0f);
}

TEST(SGD, MomentumDampeningAndWeightDecayMatchPyTorch) {
  auto model = small_conv_model();
  SGD sgd(model->named_parameters(), SGDOptions{5e-2, 0.9, 0.1, 1e-3, false});
  replay("sgd_case", *model, sgd);
}

TEST(SGD, NesterovMatchesPyTorch) {
  auto model = small_conv_model();
  SGD sgd(model->named_parameters(), SGDOptions{5e-2, 0.9, 0.0, 0.0, true});
  replay("sgd_nesterov_case", *model, sgd);
}

TEST(Optimizer, SkipsParametersWithoutGradient) {
  auto model = small_conv_model();
  model->at(0).set_frozen(true);
  const std::vector<float> frozen = model->at(0).parameters()[0].to_vector();
  Adam adam(model->named_parameters());
  Generator gen(1);
  sum((*model)(Tensor::uniform({1, 2, 6, 6}, -1, 1, gen))).backward();
  adam.step();
  EXPECT_EQ(model->at(0).parameters()[0].to_vector(), frozen);
  EXPECT_EQ(adam.state()[2].second.item(), 0.0f);  // 0.weight.step
  EXPECT_EQ(adam.state()[8].second.item(), 1.0f);  // 2.weight.step
}

TEST(Optimizer, StateLoadsBackAndReportsMismatches) {
  auto model = small_conv_model();
  Adam a(model->named_parameters()), b(model->named_parameters());
  Generator gen(2);
  sum((*model)(Tensor::uniform({1, 2, 6, 6}, -1, 1, gen))).backward();
  a.step();
  nn::NamedTensors saved;
  for (const auto& [name, t] : a.state()) saved.emplace_back(name, t.clone());
  b.load_state(saved, "saved");
  for (std::size_t i = 0; i < saved.size(); ++i)
    EXPECT_EQ(b.state()[i].second.to_vector(), saved[i].second.to_vector()) << saved[i].first;
  saved.pop_back();
  try {
    b.load_state(saved, "saved");
    FAIL() << "a missing entry must be reported";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("missing '2.bias.step'"), std::string::npos) << e.what();
  }
}

TEST(Optimizer, RejectsInvalidOptions) {
  auto model = small_conv_model();
  EXPECT_THROW(Adam(model->named_parameters(), AdamOptions{1e-3, 1.0}), ValueError);
  EXPECT_THROW(SGD(model->named_parameters(), SGDOptions{1e-2, 0.0, 0.0, 0.0, true}), ValueError);
  EXPECT_EQ(nlohmann::json::parse(Adam(model->named_parameters()).options_json())["lr"], 1e-3);
}

}  // namespace
}  // namespace vqgrasp::optim
