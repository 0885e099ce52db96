// Fuzz target: the calibration observations CSV reader.
#include "fuzz_input.hpp"
#include "vqgrasp/kinematics/observations.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("observations");
  const auto path = vqgrasp::fuzz::write_input(dir, "observations.csv", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] { vqgrasp::kinematics::read_observations(path); });
  return 0;
}
