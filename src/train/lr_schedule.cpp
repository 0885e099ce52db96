// Learning-rate schedules: parsing and the factor per epoch.
#include "vqgrasp/train/lr_schedule.hpp"

#include <cmath>
#include <cstdio>

#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::train {

LrSchedule LrSchedule::parse(const std::string& spec) {
  LrSchedule s;
  if (spec == "constant") return s;
  if (spec == "cosine") {
    s.kind_ = Kind::kCosine;
    return s;
  }
  int epochs = 0, used = 0;
  double gamma = 0;
  if (std::sscanf(spec.c_str(), "step:%d:%lf%n", &epochs, &gamma, &used) == 2 &&
      used == static_cast<int>(spec.size()) && epochs > 0 && gamma > 0 && gamma <= 1) {
    s.kind_ = Kind::kStep;
    s.step_epochs_ = epochs;
    s.step_gamma_ = gamma;
    return s;
  }
  throw ValueError("learning-rate schedule '" + spec +
                   "' is not constant, cosine or step:E:G (E epochs > 0, G in (0, 1])");
}

double LrSchedule::factor(int epoch, int epochs) const {
  switch (kind_) {
    case Kind::kCosine:
      return epochs > 0 ? 0.5 * (1.0 + std::cos(kPi * (epoch - 1) / epochs)) : 1.0;
    case Kind::kStep:
      return std::pow(step_gamma_, (epoch - 1) / step_epochs_);
    case Kind::kConstant:
      break;
  }
  return 1.0;
}

std::string LrSchedule::to_string() const {
  switch (kind_) {
    case Kind::kCosine:
      return "cosine";
    case Kind::kStep: {
      char text[64];  // the shortest spelling of gamma that reads back exactly
      for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(text, sizeof text, "step:%d:%.*g", step_epochs_, digits, step_gamma_);
        if (parse(text).step_gamma_ == step_gamma_) break;
      }
      return text;
    }
    case Kind::kConstant:
      break;
  }
  return "constant";
}

}  // namespace vqgrasp::train
