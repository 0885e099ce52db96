// VectorQuantizer: nearest code, straight-through gradient, loss terms, EMA updates with Laplace
// smoothing, freezing, perplexity and code usage, and the restart of idle codes.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/pytorch_fixture.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/state_dict.hpp"
#include "vqgrasp/nn/vector_quantizer.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::nn {
namespace {

// K = 3 codes in D = 2: (0, 0), (1, 0), (0, 1).
void set_codebook(Tensor codebook) {
  const float values[] = {0, 0, 1, 0, 0, 1};
  for (int i = 0; i < 6; ++i) codebook.data()[i] = values[i];
}

// Input [1, 2, 1, 2]: vectors (0.9, 0.2) -> code 1 and (0.1, -0.1) -> code 0.
Tensor two_vectors() {
  return Tensor::from_vector({1, 2, 1, 2}, {0.9f, 0.1f, 0.2f, -0.1f}, true);
}

TEST(VectorQuantizer, PicksTheNearestCodeAndReportsUsage) {
  Generator gen(1);
  VectorQuantizer vq(VectorQuantizerOptions{3, 2}, gen);
  set_codebook(vq.codebook());
  const VectorQuantizerOutput out = vq.forward(two_vectors());
  EXPECT_EQ(out.indices.to_vector(), (std::vector<float>{1, 0}));
  EXPECT_EQ(out.quantized.to_vector(), (std::vector<float>{1, 0, 0, 0}));
  EXPECT_NEAR(out.perplexity, 2.0f, 1e-5);  // two codes, equally used
  EXPECT_NEAR(out.codes_used, 2.0f / 3.0f, 1e-6);
}

TEST(VectorQuantizer, LossIsCodebookPlusBetaCommitment) {
  Generator gen(2);
  VectorQuantizer vq(VectorQuantizerOptions{3, 2}, gen);
  set_codebook(vq.codebook());
  const VectorQuantizerOutput out = vq.forward(two_vectors());
  // Squared errors: (0.1^2 + 0.2^2) + (0.1^2 + 0.1^2) = 0.07 over 4 elements.
  const float mse = 0.07f / 4;
  EXPECT_NEAR(out.loss.item(), mse * 1.25f, 1e-7);
  out.loss.backward();
  // d/dz of 0.25 mse(sg(q), z) = 0.25 * 2 (z - q) / 4; the codebook gets 2 (q - z) / 4.
  const Tensor grad_code = vq.codebook().grad();
  EXPECT_NEAR(grad_code.data()[2], 2 * (1 - 0.9f) / 4, 1e-7);  // code 1, x
  EXPECT_NEAR(grad_code.data()[3], 2 * (0 - 0.2f) / 4, 1e-7);  // code 1, y
  EXPECT_EQ(grad_code.data()[4], 0.0f);                        // code 2 unused
}

TEST(VectorQuantizer, GradientPassesStraightThrough) {
  Generator gen(3);
  VectorQuantizer vq(VectorQuantizerOptions{3, 2}, gen);
  set_codebook(vq.codebook());
  const Tensor z = two_vectors();
  const Tensor r = Tensor::from_vector({1, 2, 1, 2}, {1, 2, 3, 4});
  sum(vq.forward(z).quantized * r).backward();
  EXPECT_EQ(z.grad().to_vector(), r.to_vector());
  EXPECT_FALSE(vq.codebook().grad().defined());
}

TEST(VectorQuantizer, EmaUpdatesWithLaplaceSmoothing) {
  Generator gen(4);
  VectorQuantizerOptions o{3, 2};
  o.ema = true;
  VectorQuantizer vq(o, gen);
  EXPECT_TRUE(vq.named_parameters().empty());
  set_codebook(vq.codebook());
  Tensor ema_w = vq.named_buffers()[2].second;
  for (std::int64_t i = 0; i < ema_w.numel(); ++i) ema_w.data()[i] = 0;
  const VectorQuantizerOutput out = vq.forward(two_vectors());
  EXPECT_NEAR(out.loss.item(), 0.25f * 0.07f / 4, 1e-7);
  // Cluster sizes 0.01 * (1, 1, 0), n = 0.02, smoothed (s + eps) / (n + 3 eps) * n.
  const float eps = 1e-5f, n = 0.02f;
  const std::vector<float> sizes = vq.named_buffers()[1].second.to_vector();
  EXPECT_NEAR(sizes[0], (0.01f + eps) / (n + 3 * eps) * n, 1e-8);
  EXPECT_NEAR(sizes[2], eps / (n + 3 * eps) * n, 1e-10);
  // Code 1 moves to ema_w / size = 0.01 * (0.9, 0.2) / size[1].
  const std::vector<float> code = vq.codebook().to_vector();
  EXPECT_NEAR(code[2], 0.01f * 0.9f / sizes[1], 1e-5);
  EXPECT_NEAR(code[3], 0.01f * 0.2f / sizes[1], 1e-5);
  EXPECT_EQ(code[4], 0.0f);  // an unused code keeps ema_w / size = 0
}

TEST(VectorQuantizer, EmaBuffersStayWhenFrozenOrInEval) {
  Generator gen(5);
  VectorQuantizerOptions o{8, 2};
  o.ema = true;
  VectorQuantizer vq(o, gen);
  const std::vector<float> before = vq.codebook().to_vector();
  vq.set_frozen(true);
  vq.forward(two_vectors());
  EXPECT_EQ(vq.codebook().to_vector(), before);
  vq.set_frozen(false);
  vq.eval();
  vq.forward(two_vectors());
  EXPECT_EQ(vq.codebook().to_vector(), before);
  vq.train();
  vq.forward(two_vectors());
  EXPECT_NE(vq.codebook().to_vector(), before);
}

// Fixture vq_case: K = 16, D = 8, z [2, 8, 3, 3]; gradients of sum(quantized * r) + loss.
TEST(VectorQuantizer, MatchesPyTorch) {
  using testing::expect_allclose;
  using testing::fixture_tensor;
  const io::SafetensorsContents f = testing::load_model_fixture("vq_case");
  Generator gen(7);
  VectorQuantizer vq(VectorQuantizerOptions{16, 8}, gen);
  load_state(vq, {{"codebook", fixture_tensor(f, "codebook")}}, "vq_case");
  Tensor z = fixture_tensor(f, "z").clone();
  z.set_requires_grad(true);
  const VectorQuantizerOutput out = vq.forward(z);
  expect_allclose(out.quantized, fixture_tensor(f, "quantized"), "quantized");
  expect_allclose(reshape(out.loss, {1}), fixture_tensor(f, "loss"), "loss");
  EXPECT_EQ(out.indices.to_vector(), fixture_tensor(f, "indices").to_vector());
  EXPECT_NEAR(out.perplexity, fixture_tensor(f, "perplexity").item(), 1e-4);
  EXPECT_NEAR(out.codes_used, fixture_tensor(f, "codes_used").item(), 1e-7);
  (sum(out.quantized * fixture_tensor(f, "r")) + out.loss).backward();
  expect_allclose(z.grad(), fixture_tensor(f, "grad.z"), "gradient of z");
  expect_allclose(vq.codebook().grad(), fixture_tensor(f, "grad.codebook"), "codebook gradient");
}

// Fixture vq_ema_case: one EMA training step (decay 0.99, eps 1e-5) from given buffers.
TEST(VectorQuantizer, EmaStepMatchesPyTorch) {
  using testing::expect_allclose;
  using testing::fixture_tensor;
  const io::SafetensorsContents f = testing::load_model_fixture("vq_ema_case");
  Generator gen(8);
  VectorQuantizerOptions o{16, 8};
  o.ema = true;
  VectorQuantizer vq(o, gen);
  load_state(vq,
             {{"codebook", fixture_tensor(f, "codebook")},
              {"ema_cluster_size", fixture_tensor(f, "ema_cluster_size")},
              {"ema_weight", fixture_tensor(f, "ema_weight")}},
             "vq_ema_case");
  const VectorQuantizerOutput out = vq.forward(fixture_tensor(f, "z"));
  expect_allclose(out.quantized, fixture_tensor(f, "quantized"), "quantized");
  expect_allclose(reshape(out.loss, {1}), fixture_tensor(f, "loss"), "loss");
  EXPECT_EQ(out.indices.to_vector(), fixture_tensor(f, "indices").to_vector());
  for (const auto& [name, buffer] : vq.named_buffers())
    expect_allclose(buffer, fixture_tensor(f, "new." + name), "updated " + name);
}

// Code 2 of set_codebook is never chosen by two_vectors(): after restart_after training batches
// it moves onto one of the two input vectors; the chosen codes 0 and 1 stay.
TEST(VectorQuantizer, RestartsACodeIdleForRestartAfterBatches) {
  for (const bool ema : {false, true}) {
    SCOPED_TRACE(ema ? "EMA" : "codebook loss");
    Generator gen(9);
    VectorQuantizerOptions o{3, 2};
    o.ema = ema;
    o.restart_after = 2;
    VectorQuantizer vq(o, gen);
    set_codebook(vq.codebook());
    if (ema) {  // as EmaUpdatesWithLaplaceSmoothing: codes 0 and 1 then follow their vectors
      Tensor ema_w = vq.named_buffers()[2].second;
      for (std::int64_t i = 0; i < ema_w.numel(); ++i) ema_w.data()[i] = 0;
    }
    EXPECT_EQ(vq.forward(two_vectors()).restarted, 0);
    EXPECT_EQ(vq.codebook().to_vector()[4], 0.0f);
    const std::vector<float> before = vq.codebook().to_vector();
    const VectorQuantizerOutput second = vq.forward(two_vectors());
    EXPECT_EQ(second.restarted, 1);
    const std::vector<float> code = vq.codebook().to_vector();
    const bool on_first = code[4] == 0.9f && code[5] == 0.2f;
    const bool on_second = code[4] == 0.1f && code[5] == -0.1f;
    EXPECT_TRUE(on_first || on_second) << code[4] << ", " << code[5];
    if (!ema) {
      EXPECT_EQ(std::vector<float>(code.begin(), code.begin() + 4),
                std::vector<float>(before.begin(), before.begin() + 4));
    }
    if (ema) {
      EXPECT_EQ(vq.named_buffers()[1].second.to_vector()[2], 1.0f);  // cluster size of one
      EXPECT_EQ(vq.named_buffers()[2].second.to_vector()[4], code[4]);
    }
  }
}

TEST(VectorQuantizer, RestartsNothingInEvalWhenFrozenOrWhenOff) {
  Generator gen(10);
  VectorQuantizerOptions o{3, 2};
  o.restart_after = 1;
  VectorQuantizer vq(o, gen);
  set_codebook(vq.codebook());
  const std::vector<float> before = vq.codebook().to_vector();
  vq.eval();
  EXPECT_EQ(vq.forward(two_vectors()).restarted, 0);
  vq.train();
  vq.set_frozen(true);
  EXPECT_EQ(vq.forward(two_vectors()).restarted, 0);
  EXPECT_EQ(vq.codebook().to_vector(), before);
  VectorQuantizer never(VectorQuantizerOptions{3, 2}, gen);
  set_codebook(never.codebook());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(never.forward(two_vectors()).restarted, 0);
  o.restart_after = -1;
  EXPECT_THROW(VectorQuantizer(o, gen), ValueError);
}

// What restarting depends on beyond the module's state (idle counts, the generator) can be saved
// and restored: a quantizer given another's restart state (and codebook) restarts the same code
// at the same vector after the same number of batches.
TEST(VectorQuantizer, RestartStateRestoresTheIdleCountsAndTheDraws) {
  VectorQuantizerOptions o{3, 2};
  o.restart_after = 2;
  Generator gen(9), other_gen(31);
  VectorQuantizer vq(o, gen), copy(o, other_gen);
  set_codebook(vq.codebook());
  EXPECT_EQ(vq.forward(two_vectors()).restarted, 0);  // code 2 idle for one batch
  const VectorQuantizerRestartState saved = vq.restart_state();
  EXPECT_EQ(saved.idle_batches, (std::vector<std::int64_t>{0, 0, 1}));
  copy.set_restart_state(saved);
  set_codebook(copy.codebook());
  EXPECT_EQ(vq.forward(two_vectors()).restarted, 1);
  EXPECT_EQ(copy.forward(two_vectors()).restarted, 1);  // idle for two batches, like vq
  EXPECT_EQ(copy.codebook().to_vector(), vq.codebook().to_vector());
  VectorQuantizerRestartState wrong = saved;
  wrong.idle_batches.push_back(0);
  EXPECT_THROW(copy.set_restart_state(wrong), ValueError);
}

TEST(VectorQuantizer, RejectsAWrongChannelCount) {
  Generator gen(6);
  VectorQuantizer vq(VectorQuantizerOptions{4, 3}, gen);
  EXPECT_THROW(vq.forward(two_vectors()), ShapeError);
}

}  // namespace
}  // namespace vqgrasp::nn
