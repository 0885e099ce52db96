// The ops against PyTorch: fixtures written by tests/fixtures/generate_fixtures.py (inputs,
// weights, outputs and every gradient), compared with rtol 1e-4 plus atol 1e-5. Inputs named
// running_* are state an op updates in place (batch norm's statistics): they take no gradient
// and are compared with the fixture's <name>_after.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/io/safetensors.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;

void expect_allclose(const Tensor& actual, const Tensor& expected, const std::string& what) {
  ASSERT_EQ(actual.shape(), expected.shape()) << what;
  for (std::int64_t i = 0; i < actual.numel(); ++i)
    ASSERT_NEAR(actual.data()[i], expected.data()[i], 1e-5 + 1e-4 * std::fabs(expected.data()[i]))
        << what << " element " << i;
}

struct Fixture {
  io::SafetensorsContents file;
  nlohmann::json params;
  std::vector<std::string> inputs;
};

std::vector<fs::path> fixtures() {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(fs::path(VQG_FIXTURE_DIR) / "ops"))
    if (entry.path().extension() == ".safetensors") paths.push_back(entry.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

Tensor run(const std::string& op, const nlohmann::json& p, const std::vector<Tensor>& in) {
  if (op == "conv2d")
    return conv2d(in[0], in[1], in[2], {p["stride"], p["padding"], p["dilation"]});
  if (op == "conv_transpose2d")
    return conv_transpose2d(in[0], in[1], in[2],
                            {p["stride"], p["padding"], p["output_padding"], p["dilation"]});
  if (op == "max_pool2d")
    return max_pool2d(in[0], {p["kernel_size"], p["stride"], p["padding"], p["dilation"]});
  if (op == "upsample_bilinear2d")
    return upsample_bilinear2d(in[0], p["scale_factor"].get<double>(), p["align_corners"]);
  if (op == "mse_loss") return mse_loss(in[0], in[1]);
  if (op == "smooth_l1_loss") return smooth_l1_loss(in[0], in[1], p["beta"].get<float>());
  if (op == "batch_norm2d") {
    BatchNormOptions o;
    o.batch_statistics = p["training"].get<bool>();
    o.update_running = o.batch_statistics;
    o.momentum = p["momentum"].get<float>();
    o.eps = p["eps"].get<float>();
    return batch_norm2d(in[0], in[1], in[2], in[3], in[4], o);
  }
  throw std::runtime_error("fixture names an unknown op " + op);
}
}  // namespace

TEST(PytorchParity, EveryFixtureMatches) {
  const auto paths = fixtures();
  ASSERT_GE(paths.size(), 17u) << "fixtures missing in " << VQG_FIXTURE_DIR;
  for (const fs::path& path : paths) {
    SCOPED_TRACE(path.filename().string());
    const io::SafetensorsContents file = io::load_safetensors(path);
    const std::string op = file.metadata.at("op");
    const auto params = nlohmann::json::parse(file.metadata.at("params"));
    std::vector<std::string> names;
    std::vector<Tensor> inputs;
    const auto is_state = [](const std::string& name) { return name.rfind("running_", 0) == 0; };
    const auto ends_with = [](const std::string& name, const std::string& tail) {
      return name.size() >= tail.size() &&
             name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    for (const auto& [name, tensor] : file.tensors) {
      if (name == "out" || name == "grad_out" || name.rfind("grad_", 0) == 0 ||
          ends_with(name, "_after"))
        continue;
      names.push_back(name);
      inputs.push_back(tensor.clone().set_requires_grad(!is_state(name)));
    }
    const Tensor out = run(op, params, inputs);
    expect_allclose(out, file.find("out"), "out");
    out.backward(file.find("grad_out"));
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (is_state(names[i]))
        expect_allclose(inputs[i], file.find(names[i] + "_after"), names[i] + "_after");
      else
        expect_allclose(inputs[i].grad(), file.find("grad_" + names[i]), "grad_" + names[i]);
    }
  }
}

}  // namespace vqgrasp
