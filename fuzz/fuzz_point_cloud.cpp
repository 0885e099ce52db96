// Fuzz target: the PCD text point cloud reader (pcdNNNN.txt) into a 640x480 depth image, and the
// hole filling its result goes through.
#include "fuzz_input.hpp"
#include "vqgrasp/data/depth.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("point_cloud");
  const auto path = vqgrasp::fuzz::write_input(dir, "pcd0100.txt", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] {
    const cv::Mat depth = vqgrasp::data::read_point_cloud_depth(path, cv::Size(64, 48));
    vqgrasp::data::inpaint_depth(depth);
  });
  return 0;
}
