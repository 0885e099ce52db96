// The learning rate over a phase's epochs: constant, cosine (PyTorch's CosineAnnealingLR with
// T_max = the phase's epochs and eta_min 0, stepped once per epoch) or step:E:G (StepLR: times G
// after every E epochs). Spelled as train_rggcnn2's --lr-schedule and recorded in checkpoints.
#pragma once

#include <string>

namespace vqgrasp::train {

class LrSchedule {
 public:
  /// Constant.
  LrSchedule() = default;
  /// "constant", "cosine" or "step:E:G" (E a positive whole number of epochs, G in (0, 1]);
  /// ValueError naming the spelling otherwise.
  static LrSchedule parse(const std::string& spec);

  /// The factor on the base learning rate in epoch `epoch` (1-based) of `epochs`.
  double factor(int epoch, int epochs) const;
  /// The spelling parse() reads back.
  std::string to_string() const;

 private:
  enum class Kind { kConstant, kCosine, kStep };
  Kind kind_ = Kind::kConstant;
  int step_epochs_ = 1;
  double step_gamma_ = 1.0;
};

}  // namespace vqgrasp::train
