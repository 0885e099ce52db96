// Fuzz target: a prediction folder's file (pcdNNNNgrasps.txt) as evaluate_iou reads it, scored
// against a fixed ground truth.
#include "fuzz_input.hpp"
#include "vqgrasp/detect/prediction_files.hpp"
#include "vqgrasp/grasp/metric.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("prediction_file");
  static const std::vector<vqgrasp::grasp::GraspRectangle> truths = {
      vqgrasp::grasp::GraspRectangle({cv::Point2d(253, 320), cv::Point2d(309, 324),
                                      cv::Point2d(307, 350), cv::Point2d(251, 346)})};
  vqgrasp::fuzz::write_input(dir, vqgrasp::detect::prediction_file_name("0100"), data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] {
    const auto predictions = vqgrasp::detect::PredictionFolder(dir).read("0100", "");
    if (predictions) vqgrasp::grasp::score_image(*predictions, truths);
  });
  return 0;
}
