// Drawing the contact sheet.
#include "vqgrasp/data/contact_sheet.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
void draw_rectangles(cv::Mat& image, const std::vector<grasp::GraspRectangle>& rectangles,
                     double scale, const cv::Scalar& colour) {
  constexpr int kShift = 4;
  for (const grasp::GraspRectangle& r : rectangles) {
    std::vector<cv::Point> poly;
    for (const cv::Point2d& c : r.corners())
      poly.emplace_back(cvRound(c.x * scale * (1 << kShift)), cvRound(c.y * scale * (1 << kShift)));
    cv::polylines(image, poly, true, colour, 1, cv::LINE_AA, kShift);
    // The jaw edges (where the fingers come down) drawn thicker.
    cv::line(image, poly[1], poly[2], colour, 2, cv::LINE_AA, kShift);
    cv::line(image, poly[3], poly[0], colour, 2, cv::LINE_AA, kShift);
  }
}
}  // namespace

cv::Mat contact_sheet(const GraspDataset& dataset, const ContactSheetOptions& options) {
  if (options.max_samples < 1 || options.columns < 1 || !(options.scale > 0))
    throw ValueError("contact_sheet: max_samples, columns and scale must be positive");
  const int n = std::min(options.max_samples, static_cast<int>(dataset.size()));
  if (n == 0) return cv::Mat(64, 64, CV_8UC3, cv::Scalar::all(255));
  std::vector<cv::Mat> thumbs;
  cv::Size cell(0, 0);
  for (int i = 0; i < n; ++i) {
    const Sample& s = dataset[static_cast<std::size_t>(i)];
    cv::Mat thumb;
    cv::resize(load_image(s), thumb, cv::Size(), options.scale, options.scale, cv::INTER_AREA);
    draw_rectangles(thumb, s.negatives, options.scale, cv::Scalar(0, 0, 255));
    draw_rectangles(thumb, s.positives, options.scale, cv::Scalar(0, 200, 0));
    const std::string label = (s.folder.empty() ? "" : s.folder + "/") + s.name;
    cv::putText(thumb, label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0), 3,
                cv::LINE_AA);
    cv::putText(thumb, label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(255), 1,
                cv::LINE_AA);
    cell.width = std::max(cell.width, thumb.cols);
    cell.height = std::max(cell.height, thumb.rows);
    thumbs.push_back(thumb);
  }
  const int columns = std::min(options.columns, n), rows = (n + columns - 1) / columns;
  constexpr int kGap = 4;
  cv::Mat sheet(rows * (cell.height + kGap) + kGap, columns * (cell.width + kGap) + kGap, CV_8UC3,
                cv::Scalar::all(40));
  for (int i = 0; i < n; ++i) {
    const cv::Mat& t = thumbs[static_cast<std::size_t>(i)];
    t.copyTo(sheet(cv::Rect(kGap + (i % columns) * (cell.width + kGap),
                            kGap + (i / columns) * (cell.height + kGap), t.cols, t.rows)));
  }
  return sheet;
}

}  // namespace vqgrasp::data
