// A small Cornell-layout folder for the labelling tests, made by the tool's own import from plain
// images drawn here: three 640x480 pictures of a dark bar on a light board (pcd0100 with depth),
// pcd0100 labelled with two positives and one negative, the others unlabelled.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/label/image_import.hpp"

namespace vqgrasp::testing {

inline cv::Mat bar_picture(int shift) {
  cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(200, 210, 220));
  cv::rectangle(bgr, cv::Rect(260 + shift, 200, 120, 40), cv::Scalar(40, 60, 90), cv::FILLED);
  return bgr;
}

inline grasp::GraspRectangle axis_rectangle(double x0, double y0, double x1, double y1) {
  return grasp::GraspRectangle(
      {cv::Point2d(x0, y0), cv::Point2d(x1, y0), cv::Point2d(x1, y1), cv::Point2d(x0, y1)});
}

/// The labelled image's rectangles as written.
inline std::vector<grasp::GraspRectangle> fixture_positives() {
  return {axis_rectangle(300, 190, 340, 250), axis_rectangle(280.5, 195.25, 310, 245)};
}
inline std::vector<grasp::GraspRectangle> fixture_negatives() {
  return {axis_rectangle(100, 100, 160, 130)};
}

/// Writes the plain images into `plain` and imports them into `cornell`.
inline void make_label_folder(const std::filesystem::path& plain,
                              const std::filesystem::path& cornell) {
  std::filesystem::create_directories(plain);
  for (int i = 0; i < 3; ++i)
    cv::imwrite((plain / ("shot" + std::to_string(i) + ".png")).string(), bar_picture(20 * i));
  cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(700));
  cv::rectangle(depth, cv::Rect(260, 200, 120, 40), cv::Scalar(650), cv::FILLED);
  cv::imwrite((plain / "shot0_depth.png").string(), depth);
  label::import_plain_images(plain, cornell);
  data::write_rectangle_file(cornell / "01" / "pcd0100cpos.txt", fixture_positives());
  data::write_rectangle_file(cornell / "01" / "pcd0100cneg.txt", fixture_negatives());
}

}  // namespace vqgrasp::testing
