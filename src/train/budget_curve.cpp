// budget.md and budget.png: a sweep's snapshots pooled over folds into one curve per model, ratio
// and seed, on the test images and out of domain, each point paired with the one before.
#include "vqgrasp/train/budget_curve.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/core.hpp>
#include <tuple>

#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/io/line_chart.hpp"
#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {
namespace fs = std::filesystem;
namespace {
std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[96];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

const CheckpointScores* find_checkpoint(const SweepCell& cell, const std::string& name) {
  for (const CheckpointScores& k : cell.checkpoints)
    if (k.name == name) return &k;
  return nullptr;
}

std::string cell_name(const SweepCell& c) {
  return cell_folder({}, c.model, c.ratio, c.seed, c.fold).string();
}

// "12/23 = 52.2 % (32.9-70.7)".
std::string accuracy_text(std::size_t successes, std::size_t images) {
  if (images == 0) return "—";
  const grasp::Interval ci =
      grasp::wilson_interval(static_cast<int>(successes), static_cast<int>(images));
  return format("%.0f/%.0f = ", static_cast<double>(successes), static_cast<double>(images)) +
         format("%.1f %% (%.1f–%.1f)",
                100.0 * static_cast<double>(successes) / static_cast<double>(images), 100 * ci.low,
                100 * ci.high);
}

// "+5 / −2, p 0.45": the images only the first gets, only the second, McNemar's p.
std::string pair_text(const PairCounts& p) {
  if (p.images == 0) return "—";
  return format("+%.0f / −%.0f, p %.2g", static_cast<double>(p.only_first),
                static_cast<double>(p.only_second), p.p_value());
}
}  // namespace

std::vector<BudgetCurve> budget_curves(const SweepResult& result) {
  std::vector<BudgetCurve> curves;
  std::vector<std::vector<std::string>> names;  // each curve's snapshot names, in epoch order
  for (const SweepCell& cell : result.cells) {
    std::vector<const CheckpointScores*> snapshots;
    for (const CheckpointScores& k : cell.checkpoints)
      if (k.name == snapshot_name(k.epoch)) snapshots.push_back(&k);
    if (snapshots.empty()) continue;
    std::sort(
        snapshots.begin(), snapshots.end(),
        [](const CheckpointScores* a, const CheckpointScores* b) { return a->epoch < b->epoch; });
    std::vector<std::string> own;
    for (const CheckpointScores* k : snapshots) own.push_back(k->name);
    auto curve = std::find_if(curves.begin(), curves.end(), [&](const BudgetCurve& c) {
      return c.model == cell.model && same_ratio(c.ratio, cell.ratio) && c.seed == cell.seed;
    });
    if (curve == curves.end()) {
      BudgetCurve fresh;
      fresh.model = cell.model;
      fresh.ratio = cell.ratio;
      fresh.seed = cell.seed;
      for (const CheckpointScores* k : snapshots) {
        BudgetPoint point;
        point.checkpoint = k->name;
        point.epoch = k->epoch;
        fresh.snapshots.push_back(point);
      }
      curves.push_back(fresh);
      names.push_back(own);
      curve = curves.end() - 1;
    } else if (names[static_cast<std::size_t>(curve - curves.begin())] != own) {
      throw ValueError("budget curve: " + cell_name(cell) +
                       " scored other snapshots than the curve's other folds");
    }
    ++curve->folds;
    curve->labelled_images += cell.labelled_images;
    const std::string who = cell_name(cell);
    for (std::size_t i = 0; i < snapshots.size(); ++i) {
      const CheckpointScores& k = *snapshots[i];
      BudgetPoint& point = curve->snapshots[i];
      ++point.folds;
      point.images += k.per_image.size();
      point.successes += k.successes;
      point.out_of_domain_images += k.out_of_domain.size();
      point.out_of_domain_successes += k.out_of_domain_successes;
      if (i == 0) continue;
      const CheckpointScores& before = *snapshots[i - 1];
      point.gain.add(pair_outcomes(k.per_image, before.per_image, who + " " + k.name, before.name));
      point.out_of_domain_gain.add(
          pair_outcomes(k.out_of_domain, before.out_of_domain, who + " " + k.name, before.name));
    }
    const CheckpointScores* best = find_checkpoint(cell, "best");
    const CheckpointScores* last = find_checkpoint(cell, "last");
    if (best && last) {
      curve->best_against_last.add(pair_outcomes(best->per_image, last->per_image, who, "last"));
      curve->out_of_domain_best_against_last.add(
          pair_outcomes(best->out_of_domain, last->out_of_domain, who, "last"));
    }
  }
  return curves;
}

void write_budget_report(const fs::path& out, const SweepResult& result,
                         const SweepOptions& options) {
  const std::vector<BudgetCurve> curves = budget_curves(result);
  if (curves.empty()) return;
  const TrainOptions& t = options.train;
  const auto steps_of = [&](int epoch) {
    return static_cast<double>(epoch) * static_cast<double>(t.grasp_batches_per_epoch);
  };
  std::string out_of_domain;
  for (const SweepCell& c : result.cells)
    if (!c.out_of_domain.empty()) out_of_domain = c.out_of_domain;
  std::string md =
      "# The budget curve: accuracy against phase 2's training steps\n\n"
      "Each cell trained once, at a constant learning rate without early stopping, and scored "
      "the snapshots of its weights after the epochs below (a snapshot holds what a run of that "
      "length ends with), with the widths raw, on its fold's test images" +
      (out_of_domain.empty() ? std::string()
                             : " and on every image of `" + out_of_domain +
                                   "` (out of domain: the same images for every fold's model, "
                                   "so each is counted once per fold)") +
      ". Pooled over the folds finished. A step is a batch of " + std::to_string(t.batch_size) +
      "; passes are steps x batch over the labelled images (an epoch is one pass when no batch "
      "count "
      "per epoch is set). *Against the one before*: the images "
      "this snapshot gets and the one before does not (+), the reverse (−), McNemar's exact p. "
      "Read the budget off these curves for every model at once; selecting a checkpoint per "
      "cell by them would score it on its own test images.\n\n";
  for (const BudgetCurve& c : curves) {
    md += "## " + c.model +
          format(", labelled ratio %g, seed %.0f", c.ratio, static_cast<double>(c.seed)) +
          format(" (%.0f folds, %.1f labelled images per fold)\n\n", static_cast<double>(c.folds),
                 static_cast<double>(c.labelled_images) / static_cast<double>(c.folds));
    md += "| epoch | steps | passes | test images | against the one before |" +
          (out_of_domain.empty() ? std::string()
                                 : " " + out_of_domain + " | against the one before |") +
          "\n| --- | --- | --- | --- | --- |" + (out_of_domain.empty() ? "" : " --- | --- |") +
          "\n";
    for (const BudgetPoint& p : c.snapshots) {
      // An epoch of one pass over the labelled images has as many steps as they fill batches.
      const double passes =
          t.grasp_batches_per_epoch > 0
              ? steps_of(p.epoch) * t.batch_size * static_cast<double>(c.folds) /
                    static_cast<double>(std::max<std::size_t>(c.labelled_images, 1))
              : p.epoch;
      md += format("| %.0f | ", p.epoch) +
            (t.grasp_batches_per_epoch > 0 ? format("%.0f", steps_of(p.epoch)) : "—") +
            format(" | %.1f | ", passes) + accuracy_text(p.successes, p.images) + " | " +
            pair_text(p.gain) + " |" +
            (out_of_domain.empty()
                 ? std::string()
                 : " " + accuracy_text(p.out_of_domain_successes, p.out_of_domain_images) + " | " +
                       pair_text(p.out_of_domain_gain) + " |") +
            "\n";
    }
    md += "\nThe best-on-validation checkpoint against the last one: test images " +
          pair_text(c.best_against_last) +
          (out_of_domain.empty()
               ? std::string()
               : ", " + out_of_domain + " " + pair_text(c.out_of_domain_best_against_last)) +
          ".\n\n";
  }
  write_text_atomically(out / "budget.md", md);

  // budget.png: the test images' curve above the out-of-domain one, their plots lined up.
  const auto chart = [&](bool domain, const std::string& title) {
    std::vector<io::Series> series;
    for (const BudgetCurve& c : curves) {
      io::Series s;
      s.label = c.model + format(" %g", c.ratio);
      for (const BudgetPoint& p : c.snapshots) {
        const std::size_t images = domain ? p.out_of_domain_images : p.images;
        const std::size_t successes = domain ? p.out_of_domain_successes : p.successes;
        if (images == 0) continue;
        const grasp::Interval ci =
            grasp::wilson_interval(static_cast<int>(successes), static_cast<int>(images));
        s.x.push_back(t.grasp_batches_per_epoch > 0 ? steps_of(p.epoch) / 1000 : p.epoch);
        s.y.push_back(100.0 * static_cast<double>(successes) / static_cast<double>(images));
        s.y_low.push_back(100 * ci.low);
        s.y_high.push_back(100 * ci.high);
      }
      if (!s.x.empty()) series.push_back(s);
    }
    io::ChartOptions o{title,
                       t.grasp_batches_per_epoch > 0 ? "phase-2 steps (thousands)"
                                                     : "phase-2 epochs (passes over the labels)",
                       "accuracy (%)", 800, 420};
    o.min_left = 70;
    o.min_right = 150;
    return series.empty() ? cv::Mat() : io::draw_line_chart(series, o);
  };
  cv::Mat image = chart(false, "Test images, pooled over folds (95% Wilson CI)");
  const cv::Mat domain = out_of_domain.empty()
                             ? cv::Mat()
                             : chart(true, out_of_domain + ", out of domain, pooled over folds");
  if (!domain.empty() && domain.cols == image.cols) cv::vconcat(image, domain, image);
  io::write_png(out / "budget.png", image);
}

}  // namespace vqgrasp::train
