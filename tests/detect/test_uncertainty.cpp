// The uncertainty measure: a detection's Q peak, and the least-sure-first order (ties kept,
// images without a peak last).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vqgrasp/detect/uncertainty.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::detect {

TEST(Uncertainty, ThePeakIsTheHighestQualityOfTheMaps) {
  Detection d;
  d.maps.quality = cv::Mat::zeros(8, 8, CV_32FC1);
  d.maps.quality.at<float>(5, 2) = 0.75f;
  d.maps.quality.at<float>(1, 6) = 0.5f;
  EXPECT_FLOAT_EQ(quality_peak(d), 0.75f);
}

TEST(Uncertainty, LeastSureFirstTiesKeptAndNoPeakLast) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  //                        0    1     2    3    4     5
  const std::vector<double> peaks{0.9, none, 0.2, 0.5, 0.2, 0.1};
  std::vector<std::size_t> items{0, 1, 2, 3, 4};  // 5 left out: only the items are ordered
  sort_least_sure_first(items, peaks);
  EXPECT_EQ(items, (std::vector<std::size_t>{2, 4, 3, 0, 1}));
  items = {4, 2};  // a tie keeps the order it is given in
  sort_least_sure_first(items, peaks);
  EXPECT_EQ(items, (std::vector<std::size_t>{4, 2}));
  items = {6};
  EXPECT_THROW(sort_least_sure_first(items, peaks), ValueError);
}

}  // namespace vqgrasp::detect
