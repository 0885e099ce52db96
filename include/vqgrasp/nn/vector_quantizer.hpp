// VectorQuantizer: the bottleneck of a VQ-VAE (van den Oord et al. 2017). Each D-dimensional
// vector of the input [N, D, H, W] is replaced by its nearest code (squared Euclidean distance)
// among K codes; the gradient passes straight through to the input. The loss is
//   codebook term  mse(quantized, sg(z))  +  beta * commitment term  mse(sg(quantized), z);
// in the EMA variant the codebook is a buffer updated by exponential moving averages of the
// assigned vectors (with Laplace smoothing of the cluster sizes) and the loss is the commitment
// term alone. Also reports perplexity and the fraction of codes in use. With restart_after > 0, a
// code that no input vector chose for that many consecutive training batches is restarted at a
// random input vector of the batch (the remedy for codebook collapse of Dhariwal et al.'s
// Jukebox and Zeghidour et al.'s SoundStream), so the codebook stays in use.
#pragma once

#include <vector>

#include "vqgrasp/core/random.hpp"
#include "vqgrasp/nn/module.hpp"
#include "vqgrasp/support/communicator.hpp"

namespace vqgrasp::nn {

struct VectorQuantizerOptions {
  std::int64_t num_codes = 512;   ///< K
  std::int64_t code_dim = 64;     ///< D
  float commitment_cost = 0.25f;  ///< beta
  bool ema = false;               ///< EMA codebook updates instead of the codebook loss
  float decay = 0.99f;            ///< EMA decay
  float epsilon = 1e-5f;          ///< Laplace smoothing of the EMA cluster sizes
  /// Restart a code unused for this many consecutive training batches (0: never).
  std::int64_t restart_after = 0;
};

struct VectorQuantizerOutput {
  Tensor quantized;            ///< [N, D, H, W], straight-through: its gradient goes to the input
  Tensor loss;                 ///< 0-d
  Tensor indices;              ///< [N, H, W], the chosen codes (float-valued integers)
  float perplexity = 0;        ///< exp(entropy of the code usage in this batch)
  float codes_used = 0;        ///< fraction of the K codes chosen at least once in this batch
  std::int64_t restarted = 0;  ///< codes restarted after this batch (restart_after > 0)
};

/// What restarting codes depends on beyond the module's state: kept by training to resume a run
/// exactly.
struct VectorQuantizerRestartState {
  std::vector<std::int64_t> idle_batches;  ///< per code, training batches since last chosen
  Generator::State generator;              ///< the draws of the vectors restarted codes move to
};

class VectorQuantizer : public Module {
 public:
  /// Codebook drawn uniform(-1/K, 1/K), or (EMA) normal(0, 1) with ema_weight normal(0, 1).
  VectorQuantizer(const VectorQuantizerOptions& options, Generator& gen);

  /// In the EMA variant, a forward pass in training mode of a module that is not frozen
  /// updates the buffers (after quantising with the codebook as it was); such a pass also
  /// restarts the codes that have been idle for restart_after batches.
  VectorQuantizerOutput forward(const Tensor& z);

  const VectorQuantizerOptions& options() const { return options_; }
  /// [K, D]: a parameter, or in the EMA variant a buffer.
  Tensor codebook() const { return codebook_; }

  /// From now on each batch is one rank's shard of a batch spread over `ranks` (which must outlive
  /// the module): perplexity, codes in use, the EMA statistics and the idle counts are the whole
  /// batch's, and a restarted code moves to a vector of the whole batch (gathered in rank order),
  /// so every rank keeps the same codebook. Every rank must then run the same forward passes.
  void share_batches_with(const Communicator& ranks);

  VectorQuantizerRestartState restart_state() const;
  /// ValueError when `state` does not hold one count per code.
  void set_restart_state(const VectorQuantizerRestartState& state);

 protected:
  void reset_own_parameters(Generator& gen) override;

 private:
  /// `usage`: per code the batch's count of vectors that chose it, then per code their sum [K, D].
  void update_ema(const std::vector<float>& usage);
  /// Counts idle batches per code (from the first K values of `usage`) and moves each code idle
  /// for restart_after batches onto a random vector of the batch. Returns how many codes were
  /// restarted.
  /// forward's work, with no trace.
  VectorQuantizerOutput quantize(const Tensor& z);
  std::int64_t restart_idle_codes(const Tensor& flat, const std::vector<float>& usage);
  /// Records the nearest-code search in ONNX terms to the open op trace (core/op_trace.hpp).
  void trace_onnx(const Tensor& z, const VectorQuantizerOutput& out) const;

  VectorQuantizerOptions options_;
  Tensor codebook_;
  Tensor ema_cluster_size_;                 ///< [K], EMA only
  Tensor ema_weight_;                       ///< [K, D], EMA only
  std::vector<std::int64_t> idle_batches_;  ///< per code, training batches since last chosen
  Generator restart_rng_;                   ///< draws the vectors restarted codes move to
  const Communicator* communicator_ = &Communicator::self();  ///< the ranks sharing a batch
};

}  // namespace vqgrasp::nn
