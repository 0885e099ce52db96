// TrainOptions as a JSON object, so that a checkpoint records how its run was trained and an
// interrupted run can be resumed with exactly the same options.
#pragma once

#include <string>

#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

/// Every field of `options`, compact JSON (doubles and the seed exactly).
std::string options_json(const TrainOptions& options);

/// The inverse of options_json; ValueError naming `source` and the field when the text is not
/// such an object.
TrainOptions options_from_json(const std::string& text, const std::string& source);

}  // namespace vqgrasp::train
