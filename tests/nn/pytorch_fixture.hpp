// Helpers for the tests that compare with PyTorch fixtures in tests/fixtures/models/ (written by
// tests/fixtures/generate_model_fixtures.py): reading a fixture and comparing tensors with
// rtol 1e-4 + atol 1e-5.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "vqgrasp/io/safetensors.hpp"

namespace vqgrasp::testing {

inline std::filesystem::path model_fixture_path(const std::string& name) {
  return std::filesystem::path(VQG_FIXTURE_DIR) / "models" / (name + ".safetensors");
}

inline io::SafetensorsContents load_model_fixture(const std::string& name) {
  return io::load_safetensors(model_fixture_path(name));
}

/// The tensor `name` of a fixture; fails the test (and throws) when absent.
inline Tensor fixture_tensor(const io::SafetensorsContents& file, const std::string& name) {
  Tensor t = file.find(name);
  if (!t.defined()) {
    ADD_FAILURE() << "fixture has no tensor '" << name << "'";
    throw std::runtime_error("missing fixture tensor " + name);
  }
  return t;
}

/// Elementwise |actual - expected| <= atol + rtol |expected|, reporting the worst element.
inline void expect_allclose(const Tensor& actual, const Tensor& expected, const std::string& what,
                            double rtol = 1e-4, double atol = 1e-5) {
  ASSERT_TRUE(actual.defined()) << what << " is undefined";
  ASSERT_EQ(shape_string(actual.shape()), shape_string(expected.shape())) << what;
  std::int64_t worst = -1;
  double worst_excess = 0.0;
  for (std::int64_t i = 0; i < actual.numel(); ++i) {
    const double a = actual.data()[i], e = expected.data()[i];
    const double excess = std::fabs(a - e) - (atol + rtol * std::fabs(e));
    if (!(excess <= worst_excess)) worst_excess = excess, worst = i;
  }
  EXPECT_LT(worst, 0) << what << ": element " << worst << " is " << actual.data()[worst]
                      << ", PyTorch " << expected.data()[worst];
}

}  // namespace vqgrasp::testing
