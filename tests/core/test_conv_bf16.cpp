// bf16 convolutions (ConvPrecision::bf16) on oneDNN against the naive float reference kernels on
// random conv2d and conv_transpose2d geometries and model-sized layers (values, input, weight and
// bias gradients, at one thread and at two); conv2d and conv_transpose2d in bf16 through the
// public ops; the precision's names, its environment variable and its fallback to fp32 on a CPU
// without AVX-512 BF16.
//
// The tolerance. bf16 keeps 8 significant bits, so rounding a float to it (to nearest) moves it
// by at most u = 2^-8 of itself, and a product of two rounded inputs lies within (2u + u^2) |a b|
// of the exact one; oneDNN sums the products (exact in float32: 8 + 8 bits) in float32, which
// adds at most n 2^-24 of S, the sum of |a b| over an output's n terms. So every output is
// within (2u + u^2 + n 2^-24) S of the exact sum (the reference kernels, which sum in double),
// and within n 2^-24 S of the exact sum of the rounded inputs. The tests check both, and that
// the outputs are far closer to the second than to the first: that bf16 ran, not float32.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "conv_geometries.hpp"
#include "core/conv_kernels.hpp"
#include "vqgrasp/core/conv.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/threads.hpp"

namespace vqgrasp::kernels {
namespace {
using namespace conv_testing;

// Why the bf16 checks are skipped where they are.
constexpr const char* kNoBf16 =
    "this CPU (as oneDNN sees it) has no AVX-512 BF16 instructions: the bf16 convolutions are not "
    "checked";

constexpr double kUnit = 1.0 / 256;  // u = 2^-8

// `x` rounded to bfloat16, to nearest even, as oneDNN's reorders round (finite x).
float to_bf16(float x) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  bits += 0x7fffu + ((bits >> 16) & 1u);
  bits &= 0xffff0000u;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

std::vector<float> rounded(const std::vector<float>& v) {
  std::vector<float> r(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) r[i] = to_bf16(v[i]);
  return r;
}

std::vector<float> magnitudes(const std::vector<float>& v) {
  std::vector<float> r(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) r[i] = std::fabs(v[i]);
  return r;
}

// One pass's outputs: the exact sums of the float inputs and of their bf16 roundings, the sums
// of the terms' magnitudes S, and the most terms an output has.
struct Expected {
  std::vector<double> exact, of_rounded, magnitude;
  double terms = 1;
};

// A pass on (a, b) into `size` outputs, as a reference kernel with the pass's roles.
template <typename Pass>
Expected expected(Pass pass, const std::vector<float>& a, const std::vector<float>& b,
                  std::size_t size, double terms) {
  std::vector<float> out(size);
  Expected e;
  e.terms = terms;
  pass(a, b, out);
  e.exact = as_double(out);
  pass(rounded(a), rounded(b), out);
  e.of_rounded = as_double(out);
  pass(magnitudes(a), magnitudes(b), out);
  e.magnitude = as_double(out);
  return e;
}

// The outputs within the bounds above; returns the largest distance to the exact sums and to the
// sums of the rounded inputs, each in units of its element's S.
std::pair<double, double> expect_bf16(const std::vector<float>& got, const Expected& want,
                                      const std::string& what) {
  EXPECT_EQ(got.size(), want.exact.size()) << what;
  const double accumulation = want.terms * std::ldexp(1.0, -24);
  double to_exact = 0, to_rounded = 0;
  for (std::size_t i = 0; i < got.size() && i < want.exact.size(); ++i) {
    const double s = want.magnitude[i] + 1e-30;
    EXPECT_LE(std::fabs(got[i] - want.exact[i]), (2 * kUnit + kUnit * kUnit + accumulation) * s)
        << what << " element " << i << " against the float sum";
    EXPECT_LE(std::fabs(got[i] - want.of_rounded[i]), accumulation * s + 1e-7)
        << what << " element " << i << " against the sum of the bf16-rounded inputs";
    to_exact = std::max(to_exact, std::fabs(got[i] - want.exact[i]) / s);
    to_rounded = std::max(to_rounded, std::fabs(got[i] - want.of_rounded[i]) / s);
  }
  return {to_exact, to_rounded};
}

// bf16's three passes (the weight gradient with the bias's) against the reference kernels, at one
// thread and at two.
void check_bf16(const ConvGeometry& g, std::uint64_t seed, const std::string& what) {
  Generator gen(seed);
  const auto image = random_vector(g.batch * g.image_size(), gen);
  const auto weight = random_vector(g.column_channels * g.patch_size(), gen);
  const auto bias = random_vector(g.column_channels, gen);
  const auto column_grad = random_vector(g.batch * g.column_channels * g.column_plane(), gen);
  const double taps = static_cast<double>(g.kernel_height * g.kernel_width);
  const double per_channel = static_cast<double>(g.batch * g.column_plane());
  const Expected forward =
      expected([&](const auto& x, const auto& w,
                   auto& out) { reference::forward(g, x.data(), w.data(), nullptr, out.data()); },
               image, weight, column_grad.size(), static_cast<double>(g.patch_size()));
  const Expected input_grad =
      expected([&](const auto& dy, const auto& w,
                   auto& out) { reference::backward_image(g, dy.data(), w.data(), out.data()); },
               column_grad, weight, image.size(), static_cast<double>(g.column_channels) * taps);
  const Expected weight_grad =
      expected([&](const auto& x, const auto& dy,
                   auto& out) { reference::backward_weight(g, x.data(), dy.data(), out.data()); },
               image, column_grad, weight.size(), per_channel);
  const Expected bias_grad = expected(
      [&](const auto& dy, const auto& one, auto& out) {
        std::fill(out.begin(), out.end(), 0.0f);
        for (std::size_t e = 0; e < dy.size(); ++e)
          out[e / static_cast<std::size_t>(g.column_plane()) %
              static_cast<std::size_t>(g.column_channels)] += dy[e] * one[0];
      },
      column_grad, std::vector<float>{1.0f}, bias.size(), per_channel);

  const auto bf16 = ConvPrecision::bf16;
  for (int threads : {1, 2}) {
    set_num_threads(threads);
    const std::string where = what + " at " + std::to_string(threads) + " thread(s)";
    std::vector<float> columns(column_grad.size()), dx(image.size()), dw(weight.size()),
        db(bias.size());
    double to_exact = 0, to_rounded = 0;
    const auto note = [&](std::pair<double, double> distances) {
      to_exact = std::max(to_exact, distances.first);
      to_rounded = std::max(to_rounded, distances.second);
    };
    onednn::forward(g, image.data(), weight.data(), nullptr, columns.data(), bf16);
    note(expect_bf16(columns, forward, where + ": forward"));
    std::vector<float> with_bias(columns.size());
    onednn::forward(g, image.data(), weight.data(), bias.data(), with_bias.data(), bf16);
    for (std::size_t e = 0; e < columns.size(); ++e)  // the bias added in float32
      EXPECT_NEAR(with_bias[e],
                  columns[e] + bias[e / static_cast<std::size_t>(g.column_plane()) %
                                    static_cast<std::size_t>(g.column_channels)],
                  1e-6 * (1 + std::fabs(with_bias[e])))
          << where << ": forward with bias, element " << e;
    onednn::backward_image(g, column_grad.data(), weight.data(), dx.data(), bf16);
    note(expect_bf16(dx, input_grad, where + ": input gradient"));
    onednn::backward_weight(g, image.data(), column_grad.data(), dw.data(), db.data(), bf16);
    note(expect_bf16(dw, weight_grad, where + ": weight gradient"));
    note(expect_bf16(db, bias_grad, where + ": bias gradient"));
    std::vector<float> dw_alone(dw.size());
    onednn::backward_weight(g, image.data(), column_grad.data(), dw_alone.data(), nullptr, bf16);
    note(expect_bf16(dw_alone, weight_grad, where + ": weight gradient without bias"));
    // bf16 ran: the outputs are the rounded inputs' sums, and off the float sums by far more.
    EXPECT_GT(to_exact, 16 * to_rounded + 1e-6) << where << ": did not run in bf16";
    if (::testing::Test::HasFailure()) break;
  }
  set_num_threads(0);
}
}  // namespace

TEST(ConvBf16, Conv2dGeometriesMatchTheReferenceWithinBf16Rounding) {
  if (!bf16_available()) GTEST_SKIP() << kNoBf16;
  check_random_geometries(conv2d_geometry, 40, 41, check_bf16);
}

TEST(ConvBf16, TransposedGeometriesMatchTheReferenceWithinBf16Rounding) {
  if (!bf16_available()) GTEST_SKIP() << kNoBf16;
  check_random_geometries(transposed_geometry, 40, 42, check_bf16);
}

TEST(ConvBf16, ModelSizedLayersMatchTheReferenceWithinBf16Rounding) {
  if (!bf16_available()) GTEST_SKIP() << kNoBf16;
  check_bf16(first_layer(), 51, "11x11 3 to 16");
  check_bf16(dilated_layer(), 52, "5x5 dilation 4, 32 to 32");
}
}  // namespace vqgrasp::kernels

namespace vqgrasp {
namespace {
using kernels::conv_testing::Gradients;

// op's output and gradients in `precision` (conv_testing::op_gradients).
template <typename Op>
Gradients run(ConvPrecision precision, Op op, const Tensor& x, const Tensor& w, const Tensor& b) {
  const ConvPrecisionScope scope(precision);
  return kernels::conv_testing::op_gradients(op, x, w, b);
}

// Within bf16's rounding of an output's terms (2u + u^2 of S, their magnitudes' sum, which is at
// most `terms` for at most that many products of values up to 1 in size); returns the largest
// difference.
double expect_bf16_near(const std::vector<float>& bf16, const std::vector<float>& fp32,
                        double terms, const std::string& what) {
  EXPECT_EQ(bf16.size(), fp32.size()) << what;
  double largest = 0;
  for (std::size_t i = 0; i < bf16.size() && i < fp32.size(); ++i) {
    const double difference = std::fabs(bf16[i] - fp32[i]);
    EXPECT_LE(difference, (2.0 / 256 + 1.0 / 65536) * terms) << what << " element " << i;
    largest = std::max(largest, difference);
  }
  return largest;
}

// `terms`: the most terms of an output or an input gradient; `sums`: of a weight or bias
// gradient.
template <typename Op>
void expect_bf16_ops(Op op, const Tensor& x, const Tensor& w, const Tensor& b, double terms,
                     double sums, const std::string& what) {
  const Gradients fp32 = run(ConvPrecision::fp32, op, x, w, b);
  const Gradients bf16 = run(ConvPrecision::bf16, op, x, w, b);
  // bf16 ran: the output is off the float one by far more than float rounding (~1e-7 terms).
  EXPECT_GT(expect_bf16_near(bf16.out, fp32.out, terms, what + ": output"), 1e-5 * terms)
      << what << ": the output is fp32's to float rounding";
  expect_bf16_near(bf16.x, fp32.x, terms, what + ": input gradient");
  expect_bf16_near(bf16.weight, fp32.weight, sums, what + ": weight gradient");
  expect_bf16_near(bf16.bias, fp32.bias, sums, what + ": bias gradient");
}
}  // namespace

// conv2d and conv_transpose2d in bf16 through the public ops and autograd, whatever the engine.
TEST(ConvBf16, OpsRunInBf16OnEitherEngine) {
  if (!bf16_available()) GTEST_SKIP() << kernels::kNoBf16;
  const ConvEngine before = conv_engine();
  Generator gen(61);
  const Tensor x = Tensor::uniform({2, 16, 17, 13}, -1.0f, 1.0f, gen);
  const Tensor w = Tensor::uniform({8, 16, 3, 3}, -1.0f, 1.0f, gen);
  const Tensor b = Tensor::uniform({8}, -1.0f, 1.0f, gen);
  const Tensor wt = Tensor::uniform({16, 8, 4, 4}, -1.0f, 1.0f, gen);
  for (const ConvEngine engine : {ConvEngine::onednn, ConvEngine::own}) {
    set_conv_engine(engine);
    const std::string on = engine == ConvEngine::own ? " (engine own)" : " (engine onednn)";
    // conv2d: 16 x 9 terms an output, 8 x 9 an input gradient, 2 x 17 x 13 a weight gradient.
    expect_bf16_ops(
        [](const Tensor& a, const Tensor& k, const Tensor& c) {
          return conv2d(a, k, c, Conv2dParams{1, 1, 1});
        },
        x, w, b, 16 * 9, 2 * 17 * 13, "conv2d" + on);
    // conv_transpose2d stride 2: 16 x 2 x 2 terms an output, 8 x 16 an input gradient, 2 x 34 x
    // 26 a bias gradient.
    expect_bf16_ops(
        [](const Tensor& a, const Tensor& k, const Tensor& c) {
          return conv_transpose2d(a, k, c, ConvTranspose2dParams{2, 1, 0, 1});
        },
        x, wt, b, 8 * 16, 2 * 34 * 26, "conv_transpose2d" + on);
  }
  set_conv_engine(before);
}

TEST(ConvBf16, PrecisionNamesReadBackAndOthersAreRefused) {
  for (const ConvPrecision p : {ConvPrecision::fp32, ConvPrecision::bf16})
    EXPECT_EQ(parse_conv_precision(to_string(p)), p);
  try {
    parse_conv_precision("fp16");
    FAIL() << "fp16 was taken";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("'fp16' is not a precision (fp32 or bf16)"),
              std::string::npos)
        << e.what();
  }
}

// bf16 where the CPU has it; elsewhere fp32, said in one line however often it is asked for
// (core.bf16_fallback runs this with oneDNN held to AVX-512 without BF16); usable_conv_precision
// answers the same without setting it.
TEST(ConvBf16, IsUsedWhereTheCpuHasItElseFp32InOneLine) {
  const ConvPrecision before = conv_precision();
  ::testing::internal::CaptureStderr();
  const ConvPrecision usable = usable_conv_precision(ConvPrecision::bf16);
  EXPECT_EQ(conv_precision(), before);
  const ConvPrecision first = set_conv_precision(ConvPrecision::bf16);
  const ConvPrecision second = set_conv_precision(ConvPrecision::bf16);
  const std::string said = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(conv_precision(), first);
  EXPECT_EQ(usable, first);
  EXPECT_EQ(second, first);
  EXPECT_EQ(usable_conv_precision(ConvPrecision::fp32), ConvPrecision::fp32);
  if (bf16_available()) {
    EXPECT_EQ(first, ConvPrecision::bf16);
    EXPECT_EQ(said, "");
  } else {
    EXPECT_EQ(first, ConvPrecision::fp32);
    EXPECT_NE(said.find("bf16 asked for, but "), std::string::npos) << said;
    EXPECT_NE(said.find("run in fp32"), std::string::npos) << said;
    EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
  }
  {
    const ConvPrecisionScope fp32(ConvPrecision::fp32);
    EXPECT_EQ(conv_precision(), ConvPrecision::fp32);
  }
  EXPECT_EQ(conv_precision(), first);
  set_conv_precision(before);
}

// VQG_PRECISION chooses the starting precision (core.bf16_environment sets it to bf16).
TEST(ConvBf16, StartsAsTheEnvironmentSays) {
  const char* env = std::getenv("VQG_PRECISION");
  const bool bf16 = env != nullptr && std::string(env) == "bf16" && bf16_available();
  EXPECT_EQ(conv_precision(), bf16 ? ConvPrecision::bf16 : ConvPrecision::fp32);
}
}  // namespace vqgrasp
