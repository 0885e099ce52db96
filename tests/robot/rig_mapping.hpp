// The camera-to-robot mapping the robot tests plan with: calibrate_mapping's synthetic rig (a
// camera 0.8 m above the table, looking down) observed and fitted as a rigid mapping, by the tool.
#pragma once

#include <filesystem>

#include "detect/tool_runner.hpp"

namespace vqgrasp::testing {

/// Writes the observations into `dir` and the fitted rigid mapping to `yaml`; false when either
/// run of calibrate_mapping fails.
inline bool fit_synthetic_rig_mapping(const std::filesystem::path& dir,
                                      const std::filesystem::path& yaml) {
  const std::filesystem::path observations = dir / "fit.csv";
  return run_tool("calibrate_mapping", "synthesize --output " + quoted(observations)).status == 0 &&
         run_tool("calibrate_mapping",
                  "fit --observations " + quoted(observations) + " --rigid-output " + quoted(yaml))
                 .status == 0;
}

}  // namespace vqgrasp::testing
