// The orders of the images to label: folder, least sure first (lowest Q peak), seeded random.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vqgrasp/label/label_order.hpp"
#include "vqgrasp/label/refusal.hpp"

namespace vqgrasp::label {
namespace {

const std::vector<bool> kLabelled = {false, true, false, false, true, false};
const std::vector<double> kPeaks = {0.9, 0.0, 0.2, 0.5, 0.1, 0.2};

TEST(LabelOrder, FolderOrderIsTheIds) {
  EXPECT_EQ(label_order(kLabelled, {}, LabelOrder::kFolder, 0),
            (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
}

TEST(LabelOrder, UncertaintyPutsTheLowestPeakFirstAndLabelledLast) {
  // Unlabelled 0 (0.9), 2 (0.2), 3 (0.5), 5 (0.2): ties keep the folder's order.
  EXPECT_EQ(label_order(kLabelled, kPeaks, LabelOrder::kUncertainty, 0),
            (std::vector<std::size_t>{2, 5, 3, 0, 1, 4}));
  EXPECT_THROW(label_order(kLabelled, {0.1}, LabelOrder::kUncertainty, 0), ValueError);
  // An image the network cannot look at (no peak) comes after those it can.
  std::vector<double> peaks = kPeaks;
  peaks[2] = std::nan("");
  EXPECT_EQ(label_order(kLabelled, peaks, LabelOrder::kUncertainty, 0),
            (std::vector<std::size_t>{5, 3, 0, 2, 1, 4}));
}

TEST(LabelOrder, RandomIsASeededPermutationOfTheUnlabelled) {
  const std::vector<std::size_t> a = label_order(kLabelled, {}, LabelOrder::kRandom, 7);
  EXPECT_EQ(a, label_order(kLabelled, {}, LabelOrder::kRandom, 7));
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(std::vector<std::size_t>(a.end() - 2, a.end()), (std::vector<std::size_t>{1, 4}));
  std::vector<std::size_t> open(a.begin(), a.end() - 2);
  std::sort(open.begin(), open.end());
  EXPECT_EQ(open, (std::vector<std::size_t>{0, 2, 3, 5}));
  // Some seed among a few gives another order (4! = 24 orders of the unlabelled).
  bool differs = false;
  for (std::uint64_t seed = 8; seed < 14; ++seed)
    differs |= label_order(kLabelled, {}, LabelOrder::kRandom, seed) != a;
  EXPECT_TRUE(differs);
}

TEST(LabelOrder, NamesRoundTripAndUnknownOnesAreRefused) {
  for (const LabelOrder o : {LabelOrder::kFolder, LabelOrder::kUncertainty, LabelOrder::kRandom})
    EXPECT_EQ(parse_label_order(to_string(o)), o);
  try {
    parse_label_order("best");
    ADD_FAILURE() << "accepted 'best'";
  } catch (const Refusal& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_NE(std::string(e.what()).find("folder, uncertainty or random"), std::string::npos);
  }
}

}  // namespace
}  // namespace vqgrasp::label
