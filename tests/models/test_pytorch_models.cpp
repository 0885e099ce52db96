// GGCNN2, GR-ConvNet3 and the VQ-VAE against PyTorch: fixtures ggcnn2_*, grconvnet3_* (from the
// authors' own class) and vqvae_* (checkpoints written by a json + struct script) for outputs,
// the input gradient and every parameter gradient, within rtol 1e-4 + atol 1e-5.
#include <gtest/gtest.h>

#include "nn/pytorch_fixture.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/vqvae.hpp"

namespace vqgrasp::models {
namespace {
using testing::expect_allclose;
using testing::fixture_tensor;

void expect_parameter_gradients(const Model& model, const io::SafetensorsContents& f) {
  for (const auto& [name, p] : model.named_parameters())
    expect_allclose(p.grad(), fixture_tensor(f, "grad." + name), "gradient of " + name);
}

// A grasp network's step on the fixture's input (tests/fixtures/generate_model_fixtures.py's
// grasp_step_case): the four maps, the summed MSE loss, the input and parameter gradients.
void expect_grasp_step(Model& model, const io::SafetensorsContents& f) {
  Tensor x = fixture_tensor(f, "input").clone();
  x.set_requires_grad(true);
  Tensor loss;
  for (const auto& [name, map] : model.forward_outputs(x)) {
    expect_allclose(map, fixture_tensor(f, "out." + name), "map " + name);
    const Tensor term = mse_loss(map, fixture_tensor(f, "target." + name));
    loss = loss.defined() ? loss + term : term;
  }
  expect_allclose(reshape(loss, {1}), fixture_tensor(f, "loss"), "loss");
  loss.backward();
  expect_allclose(x.grad(), fixture_tensor(f, "grad.input"), "input gradient");
  expect_parameter_gradients(model, f);
}

TEST(PyTorchParity, Ggcnn2ForwardAndBackward) {
  CheckpointInfo info;
  auto model = load_model(testing::model_fixture_path("ggcnn2_checkpoint"), &info);
  EXPECT_EQ(info.model, "ggcnn2");
  expect_grasp_step(*model, testing::load_model_fixture("ggcnn2_case"));
}

// Training mode (batch statistics, running ones updated) then evaluation mode.
TEST(PyTorchParity, GrConvNet3TrainingAndEvaluation) {
  CheckpointInfo info;
  auto model = load_model(testing::model_fixture_path("grconvnet3_checkpoint"), &info);
  EXPECT_EQ(info.model, "grconvnet3");
  const io::SafetensorsContents f = testing::load_model_fixture("grconvnet3_case");
  model->train();
  expect_grasp_step(*model, f);
  std::size_t statistics = 0;
  for (const auto& [name, buffer] : model->named_buffers())
    if (name.find("running") != std::string::npos) {
      expect_allclose(buffer, fixture_tensor(f, "after." + name), name + " after the step");
      ++statistics;
    }
  EXPECT_EQ(statistics, 2u * 15u);  // 15 batch norms: 5 in the trunk, 2 in each residual block
  model->eval();
  autograd::NoGradGuard no_grad;
  for (const auto& [name, map] : model->forward_outputs(fixture_tensor(f, "input")))
    expect_allclose(map, fixture_tensor(f, "eval." + name), "evaluation map " + name);
}

TEST(PyTorchParity, VqvaeForwardAndBackward) {
  auto model =
      std::dynamic_pointer_cast<VQVAE>(load_model(testing::model_fixture_path("vqvae_checkpoint")));
  ASSERT_TRUE(model);
  const io::SafetensorsContents f = testing::load_model_fixture("vqvae_case");
  Tensor x = fixture_tensor(f, "input").clone();
  x.set_requires_grad(true);
  const VQVAEOutput out = model->forward(x);
  expect_allclose(out.reconstruction, fixture_tensor(f, "reconstruction"), "reconstruction");
  expect_allclose(reshape(out.vq.loss, {1}), fixture_tensor(f, "vq_loss"), "vq loss");
  EXPECT_EQ(out.vq.indices.to_vector(), fixture_tensor(f, "indices").to_vector());
  EXPECT_NEAR(out.vq.perplexity, fixture_tensor(f, "perplexity").item(), 1e-4);
  EXPECT_NEAR(out.vq.codes_used, fixture_tensor(f, "codes_used").item(), 1e-7);
  const Tensor loss = mse_loss(out.reconstruction, x) + out.vq.loss;
  expect_allclose(reshape(loss, {1}), fixture_tensor(f, "loss"), "loss");
  loss.backward();
  expect_allclose(x.grad(), fixture_tensor(f, "grad.input"), "input gradient");
  expect_parameter_gradients(*model, f);
}

}  // namespace
}  // namespace vqgrasp::models
