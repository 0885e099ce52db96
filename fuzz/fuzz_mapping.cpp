// Fuzz target: the grasp mapping file reader (FileStorage YAML, affine or rigid), and applying
// what it read to one camera pose.
#include "fuzz_input.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("mapping");
  const auto path = vqgrasp::fuzz::write_input(dir, "mapping.yaml", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] {
    const vqgrasp::kinematics::GraspMapping mapping = vqgrasp::kinematics::load_mapping(path);
    vqgrasp::kinematics::Vector7d camera;
    camera << 0.1, 0.0, 0.7, 1.0, 0.0, 0.0, 0.0;
    vqgrasp::kinematics::apply_mapping(mapping, camera);
  });
  return 0;
}
