// The six models: parameter counts, 300x300 output shapes (GGCNN's at any size), the factory and
// its options, and the cascade's phase-2 operations (freezing the representation, re-initialising
// the decoder).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "vqgrasp/core/gradcheck.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/models/cascade.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/ggcnn.hpp"
#include "vqgrasp/models/ggcnn2.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/models/summary.hpp"
#include "vqgrasp/nn/state_dict.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::models {
namespace {

const nn::TracedCall& traced(const ModelSummary& s, const std::string& path) {
  for (const nn::TracedCall& c : s.layers)
    if (c.path == path) return c;
  throw Error("no traced call " + path);
}

TEST(Models, ParameterCounts) {
  EXPECT_EQ(make_model("ggcnn")->parameter_count(), 67604);
  EXPECT_EQ(make_model("ggcnn2")->parameter_count(), 70548);
  EXPECT_EQ(make_model("ggcnn2", R"({"upsampling": "transposed"})")->parameter_count(), 70548);
  EXPECT_EQ(make_model("vqvae")->parameter_count(), 694851);
  EXPECT_EQ(make_model("rggcnn")->parameter_count(), 694851 + 67604);
  EXPECT_EQ(make_model("rggcnn2")->parameter_count(), 694851 + 70548);
  EXPECT_EQ(make_model("ggcnn", R"({"input_channels": 1})")->parameter_count(),
            67604 - 2 * 81 * 32);
}

TEST(Models, GgcnnKeeps300x300) {
  const ModelSummary s = summarize(*make_model("ggcnn"));
  EXPECT_EQ(traced(s, "convt3").output_shape, (Shape{1, 32, 301, 301}));
  EXPECT_EQ(traced(s, "width_output").output_shape, (Shape{1, 1, 300, 300}));
  EXPECT_EQ(s.total_parameters, 67604);
}

// A side the layers do not keep (224 -> 228) is zero-padded to a multiple of 12 and the maps
// cropped back: the maps match the input's size, equal the centre of the maps of the input padded
// by hand, and pass gradients to the input.
TEST(Models, GgcnnMapsMatchAnyInputSize) {
  Generator gen(5);
  GGCNN model(GGCNNOptions{1}, gen);
  const Tensor x = Tensor::uniform({1, 1, 22, 31}, -1, 1, gen, true);
  const grasp::NetworkMaps<Tensor> maps = model.forward(x);
  for (const Tensor* map : {&maps.quality, &maps.cos2, &maps.sin2, &maps.width})
    EXPECT_EQ(map->shape(), (Shape{1, 1, 22, 31}));

  // 22 -> 24 (1 row before, 1 after); 31 -> 36 (2 columns before, 3 after).
  const Tensor rows =
      concat({Tensor::zeros({1, 1, 1, 31}), x.detach(), Tensor::zeros({1, 1, 1, 31})}, 2);
  const Tensor padded =
      concat({Tensor::zeros({1, 1, 24, 2}), rows, Tensor::zeros({1, 1, 24, 3})}, 3);
  const Tensor whole = model.forward(padded).width;
  ASSERT_EQ(whole.shape(), (Shape{1, 1, 24, 36}));
  const std::vector<float> cropped = narrow(narrow(whole, 2, 1, 22), 3, 2, 31).to_vector();
  const std::vector<float> got = maps.width.to_vector();
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], cropped[i]) << i;

  sum(maps.width).backward();
  float gradient = 0;
  for (float g : x.grad().to_vector()) gradient += std::fabs(g);
  EXPECT_GT(gradient, 0);
}

TEST(Models, GrConvNet3At224AsSkumrasNetwork) {
  // skumra's released Cornell network (channel_size 16): 479,156 parameters, and 1,615 buffer
  // values (15 batch norms' statistics and batch counters) make the file's 480,771.
  auto released = make_model("grconvnet3", R"({"channels": 16})");
  EXPECT_EQ(released->parameter_count(), 479156);
  std::int64_t buffers = 0;
  for (const auto& [name, b] : released->named_buffers()) buffers += b.numel();
  EXPECT_EQ(buffers, 1615);
  const ModelSummary s = summarize(*released, 224, 224);
  EXPECT_EQ(traced(s, "conv3").output_shape, (Shape{1, 64, 56, 56}));
  EXPECT_EQ(traced(s, "res5").output_shape, (Shape{1, 64, 56, 56}));
  EXPECT_EQ(traced(s, "conv4").output_shape, (Shape{1, 32, 113, 113}));
  EXPECT_EQ(traced(s, "conv5").output_shape, (Shape{1, 16, 225, 225}));
  EXPECT_EQ(traced(s, "width_output").output_shape, (Shape{1, 1, 224, 224}));
  EXPECT_EQ(make_model("grconvnet3")->input_channels(), 4);
  EXPECT_THROW(make_model("grconvnet3", R"({"dropout": 1.0})"), ValueError);
}

// skumra's residual block (conv, batch norm, ReLU, conv, batch norm, plus the input) by central
// differences, with both kinds of batch-norm statistics; the whole network's gradients are
// checked against the authors' class (PyTorchParity.GrConvNet3TrainingAndEvaluation).
TEST(Models, GrConvNet3ResidualBlockGradients) {
  auto model = make_model("grconvnet3", R"({"channels": 2})", 5);
  auto& block = dynamic_cast<nn::Layer&>(model->submodule("res3"));
  Generator gen(6);
  const Tensor x = Tensor::uniform({2, 8, 5, 5}, -1, 1, gen, true);
  std::vector<Tensor> inputs = {x};
  for (const Tensor& p : block.parameters()) inputs.push_back(p);
  GradcheckOptions o;
  o.max_elements_per_input = 24;
  o.step = 2e-3;  // a ReLU: a small step keeps central differences off its kinks
  for (const bool training : {true, false}) {
    block.train(training);
    const GradcheckResult r =
        gradcheck([&](const std::vector<Tensor>& in) { return block(in[0]); }, inputs, o);
    EXPECT_TRUE(r.ok) << (training ? "training: " : "evaluation: ") << r.report;
    EXPECT_GT(r.checked, 100);
  }
}

TEST(Models, Rggcnn2LatentAndMaps) {
  const ModelSummary s = summarize(*make_model("rggcnn2"));
  EXPECT_EQ(traced(s, "vqvae.vq").output_shape, (Shape{1, 64, 75, 75}));
  EXPECT_EQ(traced(s, "vqvae.decoder").output_shape, (Shape{1, 3, 300, 300}));
  EXPECT_EQ(traced(s, "grasp.features.13").output_shape, (Shape{1, 32, 75, 75}));
  EXPECT_EQ(traced(s, "grasp.pos_output").output_shape, (Shape{1, 1, 300, 300}));
  std::int64_t sum_of_rows = 0;
  for (const nn::TracedCall& c : s.layers) sum_of_rows += c.parameters;
  EXPECT_EQ(sum_of_rows, s.total_parameters);
  const std::string text = format_summary(s);
  EXPECT_NE(text.find("\ntotal parameters: 765399\n"), std::string::npos);
}

TEST(Models, SummaryRestoresTrainingMode) {
  auto model = make_model("ggcnn");
  summarize(*model, 60, 60);
  EXPECT_TRUE(model->is_training());
}

TEST(Factory, OptionsRoundTripAndSeeds) {
  for (const std::string& name : model_names()) {
    auto a = make_model(name, "{}", 3);
    auto b = make_model(name, a->options_json(), 3);
    EXPECT_EQ(a->options_json(), b->options_json()) << name;
    EXPECT_EQ(a->name(), name);
    EXPECT_EQ(a->parameters()[0].to_vector(), b->parameters()[0].to_vector()) << name;
  }
  EXPECT_NE(make_model("ggcnn", "{}", 1)->parameters()[0].to_vector(),
            make_model("ggcnn", "{}", 2)->parameters()[0].to_vector());
}

TEST(Registry, ACascadeNamesTheGraspNetworkItsOptionsAreKeyedBy) {
  for (const ModelEntry& entry : model_registry()) {
    if (!entry.has_pretraining()) continue;
    const ModelEntry* grasp = find_model(entry.cascade_grasp_network);
    ASSERT_NE(grasp, nullptr) << entry.name;
    EXPECT_TRUE(grasp->is_grasp_model && !grasp->has_pretraining()) << entry.name;
    // The cascade takes its grasp network's options under that network's name.
    const nlohmann::json options = {{entry.cascade_grasp_network, {{"input_channels", 1}}},
                                    {"vqvae", {{"input_channels", 1}}}};
    EXPECT_EQ(make_model(entry.name, options.dump())->input_channels(), 1) << entry.name;
  }
  EXPECT_EQ(find_model("rggcnn2")->cascade_grasp_network, "ggcnn2");
  EXPECT_FALSE(find_model("ggcnn2")->has_pretraining());
}

TEST(Factory, RejectsUnknownNamesAndOptions) {
  EXPECT_THROW(make_model("resnet"), ValueError);
  try {
    make_model("ggcnn2", R"({"filter": [1, 2, 3, 4]})");
    FAIL();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown option 'filter'"), std::string::npos);
  }
  EXPECT_THROW(make_model("ggcnn2", R"({"upsampling": "nearest"})"), ValueError);
  EXPECT_THROW(make_model("rggcnn2", R"({"ggcnn": {}})"), ValueError);
  EXPECT_THROW(make_model("vqvae", "{not json"), ValueError);
  EXPECT_THROW(make_model("rggcnn2", R"({"ggcnn2": {"input_channels": 1}})"), ValueError);
}

TEST(Cascade, AMatchedDecoderOutputSpreadsLikeTheInput) {
  auto model = make_model("rggcnn2", R"({"vqvae": {"hidden_channels": 32, "code_dim": 16}})", 4);
  auto& cascade = dynamic_cast<Cascade&>(*model);
  Generator gen(5);
  const Tensor x = Tensor::normal({2, 3, 32, 32}, 0.0f, 0.15f, gen);
  const auto spread = [](const Tensor& t) {
    const std::vector<float> v = t.to_vector();
    double sum = 0, squares = 0;
    for (float a : v) sum += a;
    for (float a : v) squares += (a - sum / v.size()) * (a - sum / v.size());
    return std::sqrt(squares / v.size());
  };
  const auto decoded = [&] {
    return spread(cascade.vqvae().decoder()(cascade.vqvae().encode(x).quantized));
  };
  cascade.freeze_representation();
  cascade.reinitialise_decoder(gen);
  const double before = decoded();
  const double gain = cascade.match_decoder_output_scale(x);
  EXPECT_NEAR(gain, spread(x) / before, 1e-6 * gain);
  EXPECT_GT(gain, 1.0) << "a fresh decoder shrinks its input's spread";
  EXPECT_NEAR(decoded(), spread(x), 1e-5);
  EXPECT_THROW(cascade.match_decoder_output_scale(Tensor::zeros({1, 3, 32, 32})), ValueError);
}

// What an options text (from a checkpoint or a command line) may ask for is bounded and of
// exactly the type asked for: a float 1e300 cast to an integer is undefined behaviour, and a
// million filters would exhaust memory while the weights are drawn.
TEST(Factory, SizesAreIntegersWithinBounds) {
  const auto error = [](const std::string& name, const std::string& options) {
    try {
      make_model(name, options);
    } catch (const ValueError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::array<std::array<const char*, 3>, 7> cases = {{
      {"ggcnn2", R"({"filters": [16, 16, 1e300, 16]})", "option 'filters'"},
      {"ggcnn", R"({"input_channels": 2.5})", "has the wrong type"},
      {"ggcnn2", R"({"filters": [16, 16, 1000000, 16]})", "must be in 1..1024"},
      {"ggcnn2", R"({"dilations": [0, 4]})", "option 'dilations'"},
      {"vqvae", R"({"num_codes": 100000000})", "option 'num_codes'"},
      {"vqvae", R"({"residual_blocks": 100000})", "option 'residual_blocks'"},
      {"vqvae", R"({"code_dim": 18446744073709551615})", "option 'code_dim'"},
  }};
  for (const auto& [name, options, expected] : cases)
    EXPECT_NE(error(name, options).find(expected), std::string::npos)
        << name << " " << options << ": " << error(name, options);
  EXPECT_EQ(error("ggcnn2", R"({"filters": [4, 4, 8, 4], "dilations": [1, 2]})"), "");
}

TEST(Cascade, Phase2FreezesTheRepresentationAndReinitialisesTheDecoder) {
  auto model = std::dynamic_pointer_cast<Cascade>(
      make_model("rggcnn2", R"({"vqvae": {"hidden_channels": 8, "residual_hidden_channels": 4,
                                           "num_codes": 16, "code_dim": 4, "ema": true}})",
                 5));
  ASSERT_TRUE(model);
  // A phase-1 VQ-VAE loads under the prefix "vqvae.".
  auto phase1 = make_model("vqvae", model->vqvae().options_json(), 6);
  nn::load_state(model->vqvae(), phase1->state(), "phase 1");
  const std::vector<float> encoder_weight = model->vqvae().encoder().parameters()[0].to_vector();
  const std::vector<float> codebook = model->vqvae().quantizer().codebook().to_vector();
  const std::vector<float> decoder_weight = model->vqvae().decoder().parameters()[0].to_vector();
  EXPECT_EQ(encoder_weight, phase1->parameters()[0].to_vector());

  model->freeze_representation();
  Generator gen(7);
  model->reinitialise_decoder(gen);
  EXPECT_NE(model->vqvae().decoder().parameters()[0].to_vector(), decoder_weight);
  EXPECT_EQ(model->vqvae().encoder().parameters()[0].to_vector(), encoder_weight);

  model->train();
  const grasp::NetworkMaps<Tensor> maps =
      model->forward(Tensor::uniform({1, 3, 16, 16}, 0, 1, gen));
  sum(maps.quality + maps.cos2 + maps.sin2 + maps.width).backward();
  for (const auto& [name, p] : model->named_parameters()) {
    const bool representation =
        name.rfind("vqvae.decoder.", 0) != 0 && name.rfind("grasp.", 0) != 0;
    EXPECT_EQ(p.grad().defined(), !representation) << name;
  }
  EXPECT_EQ(model->vqvae().quantizer().codebook().to_vector(), codebook);  // EMA frozen
}

}  // namespace
}  // namespace vqgrasp::models
