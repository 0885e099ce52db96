// Image-by-image comparisons of sweep cells: two cells' outcomes on the same test images (both
// right, only one, neither; McNemar's exact p), and two sweeps of the same cells under different
// settings (a cheaper protocol against the full one, say) compared per fold and pooled over the
// folds both have finished, with the recorded options that differ.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vqgrasp/train/ratio_sweep.hpp"

namespace vqgrasp::train {

/// Two detectors' outcomes on the same images.
struct PairCounts {
  std::size_t images = 0, both = 0, only_first = 0, only_second = 0, neither = 0;

  /// McNemar's exact test on only_first against only_second.
  double p_value() const;
  /// Adds `other`'s images.
  void add(const PairCounts& other);
};

/// Pairs the outcomes by image id. ValueError naming `first_name` and `second_name` when the two
/// did not score the same images.
PairCounts pair_outcomes(const std::vector<ImageOutcome>& first,
                         const std::vector<ImageOutcome>& second, const std::string& first_name,
                         const std::string& second_name);

/// One model at one ratio and seed in two sweeps, on the folds both have finished: per fold
/// (`folds` one entry) or pooled over them.
struct SettingsComparison {
  std::string model;
  double ratio = 0;
  std::uint64_t seed = 0;
  std::vector<int> folds;
  int first_epochs = 0, second_epochs = 0;  ///< phase-2 epochs run (summed when pooled)
  double first_seconds = 0, second_seconds = 0;
  PairCounts pairs;  ///< only_first: images only the first sweep's cell gets right
  /// The recorded options that differ, "crop.output_size: 224 / 300" (first / second), or a note
  /// that a sweep's cell did not record them; empty when every recorded option agrees.
  std::vector<std::string> differing_options;

  /// Each sweep's successes on the paired images.
  std::size_t first_successes() const { return pairs.both + pairs.only_first; }
  std::size_t second_successes() const { return pairs.both + pairs.only_second; }
};

/// Per model, ratio, seed and fold present in both sweeps, in the first sweep's order.
/// ValueError when a pair of cells scored different images.
std::vector<SettingsComparison> compare_sweeps(const SweepResult& first, const SweepResult& second);

/// The per-fold rows summed per model, ratio and seed (p recomputed; options differences of
/// every fold, each named once).
std::vector<SettingsComparison> pool_comparisons(const std::vector<SettingsComparison>& per_fold);

/// The same cells compared on an out-of-domain set (compare_sweeps of both sweeps'
/// out_of_domain_view), and the set's name.
struct OutOfDomainRows {
  std::string set;
  std::vector<SettingsComparison> rows;
};

/// A Markdown report of `per_fold` (as compare_sweeps gives it): the pooled table with each
/// sweep's accuracy and Wilson interval on the paired images, the discordant counts and p, the
/// options that differ, then the per-fold table; and the same two tables out of domain when
/// `out_of_domain` has rows. `first_label` and `second_label` name the sweeps.
std::string comparison_markdown(const std::vector<SettingsComparison>& per_fold,
                                const std::string& first_label, const std::string& second_label,
                                const OutOfDomainRows& out_of_domain = {});

}  // namespace vqgrasp::train
