// table1.md, table1.json and table1.png of a ratio sweep (and table1_calibrated.*, the same with
// the widths calibrated, once every cell has those scores; table1_out_of_domain.*, the same on the
// out-of-domain images; budget.md and .png when the cells kept snapshots).
#include "vqgrasp/train/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/io/line_chart.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/budget_curve.hpp"
#include "vqgrasp/train/options_json.hpp"
#include "vqgrasp/train/sweep_comparison.hpp"

namespace vqgrasp::train {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {
std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[96];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

template <typename Row>
const Row* find_row(const std::vector<Row>& all, const std::string& model, double ratio) {
  for (const Row& s : all)
    if (s.model == model && same_ratio(s.ratio, ratio)) return &s;
  return nullptr;
}

// Mean and sample standard deviation (0 for fewer than two values).
std::pair<double, double> mean_sd(const std::vector<double>& values) {
  double mean = 0, squares = 0;
  for (double v : values) mean += v / static_cast<double>(values.size());
  for (double v : values) squares += (v - mean) * (v - mean);
  return {mean,
          values.size() > 1 ? std::sqrt(squares / static_cast<double>(values.size() - 1)) : 0.0};
}
}  // namespace

std::optional<double> paper_accuracy(const std::string& model, double ratio) {
  // Table 1 of the RGGCNN2 paper: RGGCNN2's accuracy per labelled ratio on Cornell, and GGCNN's
  // (trained on every label).
  static const std::map<double, double> rggcnn2 = {
      {0.1, 83.1}, {0.3, 94.4}, {0.5, 92.1}, {0.7, 95.5}, {0.9, 95.5}};
  if (model == "ggcnn" && same_ratio(ratio, 1.0)) return 73.0;
  if (model != "rggcnn2") return std::nullopt;
  for (const auto& [r, accuracy] : rggcnn2)
    if (same_ratio(r, ratio)) return accuracy;
  return std::nullopt;
}

std::vector<PooledCell> pool_folds(const SweepResult& result) {
  std::vector<PooledCell> out;
  for (const SweepCell& c : result.cells) {
    bool seen = false;
    for (const PooledCell& p : out)
      seen = seen || (p.model == c.model && same_ratio(p.ratio, c.ratio) && p.seed == c.seed);
    if (seen) continue;
    PooledCell p;
    p.model = c.model, p.ratio = c.ratio, p.seed = c.seed;
    std::vector<double> per_fold;
    for (const SweepCell& d : result.cells)
      if (d.model == c.model && same_ratio(d.ratio, c.ratio) && d.seed == c.seed) {
        ++p.folds;
        p.images += d.images;
        p.successes += d.successes;
        p.seconds += d.seconds;
        per_fold.push_back(100 * d.accuracy);
      }
    p.accuracy =
        p.images > 0 ? static_cast<double>(p.successes) / static_cast<double>(p.images) : 0;
    const grasp::Interval ci =
        grasp::wilson_interval(static_cast<int>(p.successes), static_cast<int>(p.images));
    p.ci_low = ci.low, p.ci_high = ci.high;
    std::tie(p.fold_mean, p.fold_sd) = mean_sd(per_fold);
    out.push_back(p);
  }
  return out;
}

std::vector<SweepSummary> summarise_sweep(const SweepResult& result, int folds) {
  const std::vector<PooledCell> pooled = pool_folds(result);
  std::vector<SweepSummary> out;
  for (const PooledCell& c : pooled) {
    if (find_row(out, c.model, c.ratio)) continue;
    SweepSummary s{c.model, c.ratio, 0, 0, 0, true};
    std::vector<double> complete, partial;
    for (const PooledCell& d : pooled)
      if (d.model == c.model && same_ratio(d.ratio, c.ratio))
        (d.folds >= static_cast<std::size_t>(folds) ? complete : partial)
            .push_back(100 * d.accuracy);
    s.complete = partial.empty();
    const std::vector<double>& values = complete.empty() ? partial : complete;
    s.seeds = values.size();
    std::tie(s.mean, s.sd) = mean_sd(values);
    out.push_back(s);
  }
  return out;
}

std::vector<PairedComparison> paired_comparisons(const SweepResult& result) {
  std::vector<PairedComparison> out;
  for (const SweepCell& c : result.cells) {
    const models::ModelEntry* entry = models::find_model(c.model);
    if (!entry || !entry->has_pretraining()) continue;
    const std::string& baseline = entry->cascade_grasp_network;
    bool seen = false;
    for (const PairedComparison& p : out)
      seen = seen || (p.cascade == c.model && same_ratio(p.ratio, c.ratio) && p.seed == c.seed);
    if (seen) continue;
    PairCounts total;
    for (const SweepCell& a : result.cells) {
      if (a.model != c.model || !same_ratio(a.ratio, c.ratio) || a.seed != c.seed) continue;
      for (const SweepCell& b : result.cells) {
        if (b.model != baseline || !same_ratio(b.ratio, c.ratio) || b.seed != c.seed ||
            b.fold != a.fold)
          continue;
        total.add(pair_outcomes(a.per_image, b.per_image, a.model, b.model));
      }
    }
    if (total.images == 0) continue;
    const PairedComparison p{c.model,       baseline,       c.ratio,          c.seed,
                             total.images,  total.both,     total.only_first, total.only_second,
                             total.neither, total.p_value()};
    out.push_back(p);
  }
  return out;
}

namespace {
// Which scores a report's cells hold.
enum class Scores { kRaw, kCalibrated, kOutOfDomain };

// The checkpoint a cell's figures come from, in words.
std::string checkpoint_words(const std::string& name) {
  if (name == "best") return "best-on-validation checkpoint";
  if (name == "last") return "last checkpoint";
  return "snapshot after phase-2 epoch " + name.substr(5);
}

// The report of `result` as <stem>.md, .json and .png; `scores` says which its cells hold (the
// title and the chart say so).
void write_report(const fs::path& out, const std::string& stem, Scores scores,
                  const SweepResult& result, const SweepOptions& options,
                  const SweepContext& context) {
  const bool calibrated = scores == Scores::kCalibrated;
  const bool out_of_domain = scores == Scores::kOutOfDomain;
  const int folds = std::max(context.folds, 1);
  const bool cross_validation = folds > 1;
  const std::vector<PooledCell> pooled = pool_folds(result);
  const std::vector<SweepSummary> summary = summarise_sweep(result, folds);
  const std::vector<PairedComparison> pairs = paired_comparisons(result);
  std::vector<double> ratios;  // every model's, in increasing order
  for (const std::string& model : options.models)
    for (double r : options.ratios_of(model))
      if (std::none_of(ratios.begin(), ratios.end(), [&](double q) { return same_ratio(q, r); }))
        ratios.push_back(r);
  std::sort(ratios.begin(), ratios.end());
  const auto runs_at = [&](const std::string& model, double r) {
    const std::vector<double>& own = options.ratios_of(model);
    return std::any_of(own.begin(), own.end(), [&](double q) { return same_ratio(q, r); });
  };
  const TrainOptions& t = options.train;

  // table1.md
  std::string md = "# Table 1: accuracy against the labelled ratio" +
                   std::string(calibrated      ? ", the widths calibrated"
                               : out_of_domain ? ", out of domain"
                                               : "") +
                   "\n\n";
  if (calibrated)
    md +=
        "Every cell scored again with the width calibration its best checkpoint stores (1 / "
        "the median ratio of detected to true opening on the images training measured it on: "
        "the labelled and validation images in cells trained before 2026-12-24, the validation "
        "images alone since, when at least 20 of them have a detection, else none; "
        "docs/accuracy.md §18). The same checkpoints, uncalibrated: table1.md.\n\n";
  const std::string assignment =
      context.fold_seed
          ? "folds of the images shuffled with seed " + std::to_string(*context.fold_seed) +
                " (image-wise, the paper's protocol: other views of a test object "
                "may be in training)"
          : std::string("folds of contiguous images, close to object-wise");
  std::string scored_on = std::to_string(context.test_images) + " test images in all";
  if (out_of_domain && !result.cells.empty())
    scored_on = "every cell scored not on its test images but on all " +
                std::to_string(result.cells.front().images) + " images of `" +
                result.cells.front().out_of_domain +
                "` (out of domain, the same images for every fold's model; pooled over folds, "
                "each image counts once per fold)";
  md += "Data `" + context.data + "`, " +
        (cross_validation ? std::to_string(folds) + "-fold cross-validation (" + assignment +
                                "; every image is a test image exactly once per cell): " +
                                std::to_string(context.train_images) + " training images per fold"
                          : "split `" + context.split +
                                "`: " + std::to_string(context.train_images) + " training images") +
        " (a share " + format("%g", t.validation_share) + " of them held back for validation), " +
        scored_on +
        ", scored with the Cornell metric (top-1, IoU > 0.25, angle within 30 degrees) from each "
        "cell's " +
        checkpoint_words(options.score_checkpoint) + ".\n\n";
  md += "Budget per run: phase 1 " + std::to_string(t.pretrain_epochs) + " epochs once per seed" +
        (cross_validation ? " and fold" : "") + " (shared by the cascades), phase 2 " +
        std::to_string(t.grasp_epochs) + " epochs of " +
        (t.grasp_batches_per_epoch > 0 ? std::to_string(t.grasp_batches_per_epoch) + " batches"
                                       : std::string("one pass")) +
        " of " + std::to_string(t.batch_size) +
        (t.patience > 0 ? ", stopped after " + std::to_string(t.patience) +
                              " epochs without a better validation accuracy"
                        : std::string()) +
        ", crop " + std::to_string(t.sample.crop.crop_size) + " to " +
        std::to_string(t.sample.crop.output_size > 0 ? t.sample.crop.output_size
                                                     : t.sample.crop.crop_size) +
        (t.sample.crop.random_rotate ? ", augmented" : "") + ", learning rate schedule " +
        t.lr_schedule.to_string() + ", width loss " + to_string(t.width_loss) +
        (t.precision == ConvPrecision::bf16 ? ", convolutions in bf16" : "") + ".\n\n";
  if (options.label_next)
    md += "Labelled images: each cell's are those of the same cell at ratio " +
          format("%g", options.label_next->ratio) + " in `" +
          options.label_next->sweep.lexically_normal().string() +
          "`, then those that cell's last checkpoint is least sure of (the lowest Q peak), "
          "instead of a random choice.\n\n";
  const bool several = options.seeds > 1;
  md += several
            ? "Cells: mean ± sd over " + std::to_string(options.seeds) +
                  " seeds of the pooled accuracy (%), the paper's figure in brackets where "
                  "it gives one.\n\n"
            : std::string("Cells: accuracy (%) ") +
                  (cross_validation ? "pooled over every fold's test images " : "") +
                  "with its Wilson 95 % interval, the paper's figure in brackets where it "
                  "gives one" +
                  (cross_validation ? "; a cell still missing folds says how many it has" : "") +
                  ".\n\n";
  const auto table_head = [&] {
    std::string head = "| model |";
    for (double r : ratios) head += format(" %g |", r);
    head += "\n| --- |";
    for (std::size_t i = 0; i < ratios.size(); ++i) head += " --- |";
    return head + "\n";
  };
  md += table_head();
  for (const std::string& model : options.models) {
    md += "| " + model + " |";
    for (double r : ratios) {
      std::string cell = runs_at(model, r) ? " … " : " ";
      const SweepSummary* s = find_row(summary, model, r);
      const PooledCell* c = find_row(pooled, model, r);
      if (s && several) {
        cell = format(" %.1f ± %.1f", s->mean, s->sd);
        if (!s->complete) cell += " (incomplete)";
      } else if (c) {
        cell = format(" %.1f (%.1f–%.1f)", 100 * c->accuracy, 100 * c->ci_low, 100 * c->ci_high);
        if (c->folds < static_cast<std::size_t>(folds))
          cell += format(" (%.0f/%.0f folds)", static_cast<double>(c->folds), folds);
      }
      if (const std::optional<double> paper = paper_accuracy(model, r); paper && !out_of_domain)
        cell += format(" [%.1f]", *paper);
      md += cell + " |";
    }
    md += "\n";
  }
  md += out_of_domain ? "\nThe paper reports no out-of-domain figures.\n\n"
                      : "\nThe paper also reports RGGCNN at 85.4–89.9 % over the ratios.\n\n";
  if (cross_validation) {
    md +=
        "## Per fold\n\nMean ± sd of the per-fold accuracies (%) of the first seed, over the "
        "folds finished.\n\n" +
        table_head();
    for (const std::string& model : options.models) {
      md += "| " + model + " |";
      for (double r : ratios) {
        const PooledCell* c = find_row(pooled, model, r);
        md += c ? format(" %.1f ± %.1f |", c->fold_mean, c->fold_sd) : std::string(" |");
      }
      md += "\n";
    }
    md += "\n";
  }
  if (!pairs.empty()) {
    md +=
        "## Paired: each cascade against its own grasp network on the same images\n\n"
        "| cascade | baseline | ratio | seed | images | both right | only the cascade | only "
        "the baseline | neither | McNemar exact p |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const PairedComparison& p : pairs)
      md += "| " + p.cascade + " | " + p.baseline +
            format(" | %g | %.0f | ", p.ratio, static_cast<double>(p.seed)) +
            std::to_string(p.images) + " | " + std::to_string(p.both) + " | " +
            std::to_string(p.only_cascade) + " | " + std::to_string(p.only_baseline) + " | " +
            std::to_string(p.neither) + format(" | %.3g |\n", p.p_value);
    md += "\n";
  }
  double phase1_seconds = 0, cell_seconds = 0;
  for (const PretrainRun& p : result.pretrain) phase1_seconds += p.seconds;
  for (const SweepCell& c : result.cells) cell_seconds += c.seconds;
  md += "## Wall time\n\nPhase 1 (minutes):";
  for (const PretrainRun& p : result.pretrain)
    md += format(" %.1f", p.seconds / 60) + " (seed " + std::to_string(p.seed) +
          (p.fold > 0 ? " fold " + std::to_string(p.fold) : "") + ")";
  md += format(". In all: phase 1 %.1f h, cells %.1f h, together %.1f h.\n\n",
               phase1_seconds / 3600, cell_seconds / 3600, (phase1_seconds + cell_seconds) / 3600);
  md += "| model | ratio | seed |" + std::string(cross_validation ? " fold |" : "") +
        " labelled images | phase-2 epochs | best val accuracy | test accuracy | minutes |\n| --- "
        "| --- | --- |" +
        (cross_validation ? " --- |" : "") + " --- | --- | --- | --- | --- |\n";
  for (const SweepCell& c : result.cells)
    md += "| " + c.model + format(" | %g | %.0f | ", c.ratio, static_cast<double>(c.seed)) +
          (cross_validation ? std::to_string(c.fold) + " | " : "") +
          std::to_string(c.labelled_images) + " | " + std::to_string(c.grasp_epochs) +
          (c.best_val_accuracy >= 0 ? format(" | %.1f %%", 100 * c.best_val_accuracy)
                                    : std::string(" | —")) +
          format(" | %.0f/%.0f", static_cast<double>(c.successes), static_cast<double>(c.images)) +
          format(" | %.1f |\n", c.seconds / 60);
  write_text_atomically(out / (stem + ".md"), md);

  // table1.json
  json cells = json::array(), pooled_json = json::array(), summaries = json::array(),
       pretrain = json::array(), paired = json::array();
  for (const SweepCell& c : result.cells) cells.push_back(json::parse(sweep_cell_json(c)));
  for (const PooledCell& c : pooled)
    pooled_json.push_back({{"model", c.model},
                           {"ratio", c.ratio},
                           {"seed", c.seed},
                           {"folds", c.folds},
                           {"images", c.images},
                           {"successes", c.successes},
                           {"accuracy", c.accuracy},
                           {"ci95", {c.ci_low, c.ci_high}},
                           {"fold_mean_percent", c.fold_mean},
                           {"fold_sd_percent", c.fold_sd},
                           {"seconds", c.seconds}});
  for (const SweepSummary& s : summary) {
    const std::optional<double> paper = paper_accuracy(s.model, s.ratio);
    summaries.push_back({{"model", s.model},
                         {"ratio", s.ratio},
                         {"seeds", s.seeds},
                         {"complete", s.complete},
                         {"mean_percent", s.mean},
                         {"sd_percent", s.sd},
                         {"paper_percent", paper ? json(*paper) : json()}});
  }
  for (const PairedComparison& p : pairs)
    paired.push_back({{"cascade", p.cascade},
                      {"baseline", p.baseline},
                      {"ratio", p.ratio},
                      {"seed", p.seed},
                      {"images", p.images},
                      {"both", p.both},
                      {"only_cascade", p.only_cascade},
                      {"only_baseline", p.only_baseline},
                      {"neither", p.neither},
                      {"mcnemar_p", p.p_value}});
  for (const PretrainRun& p : result.pretrain)
    pretrain.push_back({{"seed", p.seed}, {"fold", p.fold}, {"seconds", p.seconds}});
  const json table{{"data", context.data},
                   {"split", context.split},
                   {"folds", folds},
                   {"train_images", context.train_images},
                   {"test_images", context.test_images},
                   {"train_options", json::parse(options_json(t))},
                   {"pretrain", pretrain},
                   {"cells", cells},
                   {"pooled", pooled_json},
                   {"paired", paired},
                   {"summary", summaries},
                   {"seconds", {{"phase1", phase1_seconds}, {"cells", cell_seconds}}}};
  write_text_atomically(out / (stem + ".json"), table.dump(2) + "\n");

  // table1.png
  std::vector<io::Series> series;
  for (std::size_t k = 0; k < options.models.size(); ++k) {
    const std::string& model = options.models[k];
    io::Series s;
    s.label = model;
    // Each model a little to the side of the ratio, so that error bars at one ratio stay apart.
    const double dodge =
        0.012 * (static_cast<double>(k) - static_cast<double>(options.models.size() - 1) / 2);
    for (double r : ratios) {
      const SweepSummary* m = find_row(summary, model, r);
      if (!m) continue;
      s.x.push_back(r + dodge);
      s.y.push_back(m->mean);
      double low = m->mean - m->sd, high = m->mean + m->sd;
      if (const PooledCell* c = several ? nullptr : find_row(pooled, model, r))
        low = 100 * c->ci_low, high = 100 * c->ci_high;
      s.y_low.push_back(low);
      s.y_high.push_back(high);
    }
    if (!s.x.empty()) series.push_back(s);
  }
  for (const std::string& model : {std::string("rggcnn2"), std::string("ggcnn")}) {
    if (out_of_domain) break;  // the paper's figures are Cornell's
    io::Series paper;
    paper.label = model + " (paper)";
    paper.markers_only = true;
    for (double r : ratios)
      if (const std::optional<double> p = paper_accuracy(model, r)) {
        paper.x.push_back(r);
        paper.y.push_back(*p);
      }
    if (!paper.x.empty()) series.push_back(paper);
  }
  const cv::Mat chart = io::draw_line_chart(
      series, {std::string(out_of_domain ? "Out-of-domain" : "Cornell") +
                   " accuracy against the labelled ratio" +
                   std::string(calibrated ? ", widths calibrated" : "") +
                   std::string(several ? " (mean, error bars ±1 sd)" : " (95% Wilson CI)"),
               "labelled ratio", "accuracy (%)", 800, 500, false, 0, 1.05});
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", chart, png))
    throw FileError((out / (stem + ".png")).string(), "cannot encode the chart");
  write_atomically(out / (stem + ".png"), [&](std::ostream& stream) {
    stream.write(reinterpret_cast<const char*>(png.data()),
                 static_cast<std::streamsize>(png.size()));
  });
}
}  // namespace

void write_sweep_report(const fs::path& out, const SweepResult& result, const SweepOptions& options,
                        const SweepContext& context) {
  write_report(out, "table1", Scores::kRaw, result, options, context);
  write_budget_report(out, result, options);
  const SweepResult out_of_domain = out_of_domain_view(result);
  if (!out_of_domain.cells.empty())
    write_report(out, "table1_out_of_domain", Scores::kOutOfDomain, out_of_domain, options,
                 context);
  if (result.cells.empty() ||
      !std::all_of(result.cells.begin(), result.cells.end(),
                   [](const SweepCell& c) { return c.calibrated.has_value(); }))
    return;
  SweepResult calibrated = result;
  for (SweepCell& c : calibrated.cells) {
    const CalibratedScores& k = *c.calibrated;
    c.accuracy = k.accuracy;
    c.ci_low = k.ci_low;
    c.ci_high = k.ci_high;
    c.successes = k.successes;
    c.per_image = k.per_image;
  }
  write_report(out, "table1_calibrated", Scores::kCalibrated, calibrated, options, context);
}

}  // namespace vqgrasp::train
