// Tensors whose values a twin holds in another layout (src/core/layout_twin.hpp), on a layout of
// the test's own: the values reversed and followed by zero padding. Read plain, a tensor gives
// its values and lets go of the twin; views share it; it goes with the last handle on the
// storage; ReLU and its backward stay on twins of one layout and fall back to plain where not;
// and on a layout that blocks channels (nChw4c) max pooling and bilinear resizing keep the plain
// ops' bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/layout_twin.hpp"
#include "vqgrasp/core/ops.hpp"
#include "vqgrasp/core/random.hpp"

namespace vqgrasp::layout {
namespace {

constexpr std::int64_t kPadding = 3;

class ReversedTwin final : public Twin {
 public:
  // Unwritten values are NaN, as a like() twin's are not yet written.
  explicit ReversedTwin(std::int64_t numel)
      : values_(numel + kPadding, std::numeric_limits<float>::quiet_NaN()), numel_(numel) {}
  static std::shared_ptr<ReversedTwin> of(const std::vector<float>& plain) {
    auto twin = std::make_shared<ReversedTwin>(static_cast<std::int64_t>(plain.size()));
    std::reverse_copy(plain.begin(), plain.end(), twin->values_.begin());
    std::fill(twin->values_.begin() + twin->numel_, twin->values_.end(), 0.0f);
    return twin;
  }
  const float* values() const override { return values_.data(); }
  float* values() override { return values_.data(); }
  std::int64_t floats() const override { return static_cast<std::int64_t>(values_.size()); }
  bool same_layout(const Twin& other) const override {
    const auto* reversed = dynamic_cast<const ReversedTwin*>(&other);
    return reversed != nullptr && reversed->numel_ == numel_;
  }
  std::int64_t channel_block() const override { return 0; }
  std::shared_ptr<Twin> like(const Shape& shape) const override {
    return std::make_shared<ReversedTwin>(shape_numel(shape));
  }
  void write_plain(float* out) const override {
    std::reverse_copy(values_.begin(), values_.begin() + numel_, out);
  }
  bool padding_is_zero() const {
    return std::all_of(values_.begin() + numel_, values_.end(), [](float v) { return v == 0.0f; });
  }

 private:
  std::vector<float> values_;
  std::int64_t numel_;
};

// "nChw4c" for a 4-d [N, C, H, W] tensor, C padded up to a multiple of 4 with zeros.
constexpr std::int64_t kLanes = 4;

class ChannelBlockedTwin final : public Twin {
 public:
  explicit ChannelBlockedTwin(const Shape& shape)
      : shape_(shape),
        blocks_((shape[1] + kLanes - 1) / kLanes),
        values_(shape[0] * blocks_ * shape[2] * shape[3] * kLanes,
                std::numeric_limits<float>::quiet_NaN()) {}
  static std::shared_ptr<ChannelBlockedTwin> of(const Tensor& plain) {
    auto twin = std::make_shared<ChannelBlockedTwin>(plain.shape());
    std::fill(twin->values_.begin(), twin->values_.end(), 0.0f);
    const float* p = plain.data();
    for (std::int64_t e = 0; e < plain.numel(); ++e) twin->values_[twin->offset(e)] = p[e];
    return twin;
  }
  const float* values() const override { return values_.data(); }
  float* values() override { return values_.data(); }
  std::int64_t floats() const override { return static_cast<std::int64_t>(values_.size()); }
  bool same_layout(const Twin& other) const override {
    const auto* blocked = dynamic_cast<const ChannelBlockedTwin*>(&other);
    return blocked != nullptr && blocked->shape_ == shape_;
  }
  std::int64_t channel_block() const override { return kLanes; }
  std::shared_ptr<Twin> like(const Shape& shape) const override {
    return std::make_shared<ChannelBlockedTwin>(shape);
  }
  void write_plain(float* out) const override {
    for (std::int64_t e = 0; e < shape_numel(shape_); ++e) out[e] = values_[offset(e)];
  }
  bool padding_is_zero() const {
    for (std::size_t v = 0; v < values_.size(); ++v) {
      const std::int64_t c =
          static_cast<std::int64_t>(v) / (shape_[2] * shape_[3] * kLanes) % blocks_ * kLanes +
          static_cast<std::int64_t>(v) % kLanes;
      if (c >= shape_[1] && values_[v] != 0.0f) return false;
    }
    return true;
  }

 private:
  // Where plain element e is.
  std::int64_t offset(std::int64_t e) const {
    const std::int64_t pixels = shape_[2] * shape_[3], C = shape_[1];
    const std::int64_t n = e / (C * pixels), c = e / pixels % C, pixel = e % pixels;
    return ((n * blocks_ + c / kLanes) * pixels + pixel) * kLanes + c % kLanes;
  }
  Shape shape_;
  std::int64_t blocks_;
  std::vector<float> values_;
};

const std::vector<float> kValues = {1.5f, -2.0f, 0.25f, -0.5f, 3.0f, 0.0f};

TEST(LayoutTwin, ATensorReadPlainGivesItsTwinsValuesAndLetsGoOfIt) {
  const Tensor t = deferred({2, 3}, ReversedTwin::of(kValues));
  const std::weak_ptr<const Twin> seen = twin_of(t);
  EXPECT_FALSE(seen.expired()) << "the tensor holds its twin until read";
  EXPECT_EQ(t.to_vector(), kValues);
  EXPECT_EQ(twin_of(t), nullptr);
  EXPECT_TRUE(seen.expired()) << "once read plain, the plain values are the only ones";
  EXPECT_EQ(t.to_vector(), kValues);
}

TEST(LayoutTwin, ViewsShareTheTwinAndOneReadServesThemAll) {
  const Tensor t = deferred({2, 3}, ReversedTwin::of(kValues));
  const Tensor view = t.detach();
  const Tensor reshaped = reshape(t, {3, 2});
  EXPECT_EQ(twin_of(view), twin_of(t));
  EXPECT_EQ(twin_of(reshaped), twin_of(t));
  EXPECT_EQ(reshaped.to_vector(), kValues);
  EXPECT_EQ(twin_of(t), nullptr);
  EXPECT_EQ(twin_of(view), nullptr);
  EXPECT_EQ(view.to_vector(), kValues);
  EXPECT_EQ(t.data(), view.data());
}

TEST(LayoutTwin, TheTwinGoesWithTheLastHandleOnItsStorage) {
  std::weak_ptr<const Twin> seen;
  {
    const Tensor t = deferred({6}, ReversedTwin::of(kValues));
    seen = twin_of(t);
    const Tensor view = t.detach();
    { const Tensor gone = t; }
    EXPECT_FALSE(seen.expired());
  }
  EXPECT_TRUE(seen.expired()) << "a tensor never read plain must not leave its twin behind";
  // A plain tensor made where the storage was has no twin.
  EXPECT_EQ(twin_of(Tensor::zeros({6})), nullptr);
}

TEST(LayoutTwin, WritingThroughDataWritesThePlainValues) {
  Tensor t = deferred({6}, ReversedTwin::of(kValues));
  t.data()[0] = 9.0f;
  EXPECT_EQ(twin_of(t), nullptr);
  EXPECT_EQ(t.to_vector()[0], 9.0f);
  EXPECT_EQ(t.to_vector()[1], kValues[1]);
}

TEST(LayoutTwin, ReluAndItsBackwardStayOnTwinsOfOneLayout) {
  const std::vector<float> grad_values = {0.5f, 1.0f, -1.0f, 2.0f, -0.25f, 4.0f};
  std::vector<float> want_relu(kValues.size()), want_grad(kValues.size());
  for (std::size_t e = 0; e < kValues.size(); ++e) {
    want_relu[e] = std::max(kValues[e], 0.0f);
    want_grad[e] = kValues[e] > 0.0f ? grad_values[e] : 0.0f;
  }
  for (const bool twinned_grad : {true, false}) {
    Tensor x = deferred({2, 3}, ReversedTwin::of(kValues));
    x.set_requires_grad(true);
    const Tensor y = relu(x);
    const auto y_twin = std::dynamic_pointer_cast<const ReversedTwin>(twin_of(y));
    ASSERT_NE(y_twin, nullptr) << "ReLU of a twin is a twin of the same layout";
    EXPECT_TRUE(y_twin->padding_is_zero());
    EXPECT_NE(twin_of(x), nullptr) << "ReLU read x's twin, not x plain";
    const Tensor grad = twinned_grad ? deferred({2, 3}, ReversedTwin::of(grad_values))
                                     : Tensor::from_vector({2, 3}, grad_values);
    y.backward(grad);
    EXPECT_EQ(x.grad().to_vector(), want_grad)
        << (twinned_grad ? "twinned" : "plain") << " output gradient";
    EXPECT_EQ(y.to_vector(), want_relu);
  }
}

TEST(LayoutTwin, ReluOfAPlainTensorIsPlain) {
  const Tensor y = relu(Tensor::from_vector({6}, kValues));
  EXPECT_EQ(twin_of(y), nullptr);
}

struct Pass {
  std::vector<float> out, grad;
  bool twinned = false;  // the op's output was a twin, with its padding zero
};

// op's output and input gradient from x, the input plain or as a channel-blocked twin, the
// output gradient plain or as a twin.
template <typename Op>
Pass run_op(Op op, const Tensor& x, const Tensor& probe, bool twinned_input, bool twinned_grad) {
  Tensor xl = twinned_input ? deferred(x.shape(), ChannelBlockedTwin::of(x)) : x.clone();
  xl.set_requires_grad(true);
  const Tensor out = op(xl);
  Pass p;
  const auto twin = std::dynamic_pointer_cast<const ChannelBlockedTwin>(twin_of(out));
  p.twinned = twin != nullptr && twin->padding_is_zero();
  out.backward(twinned_grad ? deferred(probe.shape(), ChannelBlockedTwin::of(probe))
                            : probe.clone());
  p.out = out.to_vector();
  p.grad = xl.grad().to_vector();
  return p;
}

// max_pool2d's 2x2 windows and upsample_bilinear2d on a twin whose layout blocks channels (6 of
// them, so one block half padding): the bits of the plain op, forward and backward, its output a
// twin of the layout, with the output gradient as a twin or plain.
TEST(LayoutTwin, PoolingAndResizingRunOnTwinsThatBlockChannels) {
  Generator gen(41);
  const Tensor x = Tensor::uniform({2, 6, 7, 6}, -1.0f, 1.0f, gen);
  const std::vector<std::pair<std::string, std::function<Tensor(const Tensor&)>>> ops = {
      {"max_pool2d", [](const Tensor& t) { return max_pool2d(t); }},
      {"upsample, corners aligned",
       [](const Tensor& t) { return upsample_bilinear2d(t, 2.0, true); }},
      {"upsample, half pixels",
       [](const Tensor& t) { return upsample_bilinear2d(t, 11, 9, false); }}};
  for (const auto& [name, op] : ops) {
    const Tensor probe = Tensor::uniform(op(x).shape(), -1.0f, 1.0f, gen);
    const Pass plain = run_op(op, x, probe, false, false);
    EXPECT_FALSE(plain.twinned) << name;
    for (const bool twinned_grad : {true, false}) {
      const Pass twinned = run_op(op, x, probe, true, twinned_grad);
      const std::string where = name + (twinned_grad ? ", twinned" : ", plain") + " gradient";
      EXPECT_TRUE(twinned.twinned) << where;
      EXPECT_EQ(twinned.out, plain.out) << where;
      EXPECT_EQ(twinned.grad, plain.grad) << where;
    }
  }
}

// Other windows read the twin plain.
TEST(LayoutTwin, PoolingOtherWindowsReadsTheTwinPlain) {
  Generator gen(42);
  const Tensor x = Tensor::uniform({1, 6, 7, 7}, -1.0f, 1.0f, gen);
  const Tensor t = deferred(x.shape(), ChannelBlockedTwin::of(x));
  const Tensor out = max_pool2d(t, MaxPool2dOptions{3, 2, 1, 1});
  EXPECT_EQ(twin_of(out), nullptr);
  EXPECT_EQ(out.to_vector(), max_pool2d(x, MaxPool2dOptions{3, 2, 1, 1}).to_vector());
}

}  // namespace
}  // namespace vqgrasp::layout
