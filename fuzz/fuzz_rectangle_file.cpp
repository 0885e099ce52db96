// Fuzz target: the Cornell rectangle file reader (pcdNNNNcpos.txt / cneg.txt), and what the
// rectangles read go through next: the training targets drawn from them and the metric.
#include "fuzz_input.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/grasp/target_maps.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("rectangle_file");
  const auto path = vqgrasp::fuzz::write_input(dir, "pcd0100cpos.txt", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] {
    const auto rectangles = vqgrasp::data::read_rectangle_file(path).rectangles;
    vqgrasp::grasp::draw_targets(rectangles, cv::Size(64, 48));
    vqgrasp::grasp::score_image(rectangles, rectangles);
  });
  return 0;
}
