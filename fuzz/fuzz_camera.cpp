// Fuzz target: the camera file reader (OpenCV FileStorage YAML; FileStorage also takes XML and
// JSON by content, so those parsers are reached too).
#include "fuzz_input.hpp"
#include "vqgrasp/kinematics/camera.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("camera");
  const auto path = vqgrasp::fuzz::write_input(dir, "camera.yaml", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] { vqgrasp::kinematics::load_camera(path); });
  return 0;
}
