// Writes the seed corpora of the fuzz targets on vqgrasp::kinematics's parsers (camera, mapping,
// observations) with the library's own writers: make_kinematics_seed_corpora DIR fills
// DIR/<target>/. (Its own program, so these targets need the kinematics library only.)
#include <filesystem>
#include <iostream>
#include <string>

#include "vqgrasp/kinematics/affine_mapping.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/observations.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"

namespace fs = std::filesystem;
using namespace vqgrasp::kinematics;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_kinematics_seed_corpora DIR\n";
    return 2;
  }
  try {
    const fs::path root = argv[1];
    for (const char* target : {"camera", "observations", "mapping"})
      fs::create_directories(root / target);
    CameraModel camera = load_camera(default_camera_file());
    save_camera(camera, (root / "camera" / "d435.yaml").string());
    camera.distortion.clear();
    save_camera(camera, (root / "camera" / "pinhole.yaml").string());
    const auto observations = synthesize_observations(SyntheticScene(), 12, 1);
    write_observations(observations, (root / "observations" / "twelve.csv").string());
    save_mapping(fit_affine_mapping(observations), (root / "mapping" / "affine.yaml").string());
    save_mapping(fit_rigid_mapping(observations), (root / "mapping" / "rigid.yaml").string());
  } catch (const std::exception& e) {
    std::cerr << "make_kinematics_seed_corpora: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
