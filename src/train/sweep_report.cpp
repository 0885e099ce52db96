// table1.md, table1.json and table1.png of a ratio sweep.
#include "vqgrasp/train/sweep_report.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "vqgrasp/io/line_chart.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/options_json.hpp"

namespace vqgrasp::train {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {
std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[96];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

const SweepSummary* find_summary(const std::vector<SweepSummary>& all, const std::string& model,
                                 double ratio) {
  for (const SweepSummary& s : all)
    if (s.model == model && s.ratio == ratio) return &s;
  return nullptr;
}
// The cell of `model` at `ratio` (the last seed's when there are several), or null.
const SweepCell* find_cell(const SweepResult& result, const std::string& model, double ratio) {
  const SweepCell* found = nullptr;
  for (const SweepCell& c : result.cells)
    if (c.model == model && c.ratio == ratio) found = &c;
  return found;
}
}  // namespace

std::optional<double> paper_accuracy(const std::string& model, double ratio) {
  // Table 1 of the RGGCNN2 paper: RGGCNN2's accuracy per labelled ratio on Cornell.
  static const std::map<double, double> rggcnn2 = {
      {0.1, 83.1}, {0.3, 94.4}, {0.5, 92.1}, {0.7, 95.5}, {0.9, 95.5}};
  if (model != "rggcnn2") return std::nullopt;
  for (const auto& [r, accuracy] : rggcnn2)
    if (std::abs(r - ratio) < 1e-9) return accuracy;
  return std::nullopt;
}

std::vector<SweepSummary> summarise_sweep(const SweepResult& result) {
  std::vector<SweepSummary> out;
  for (const SweepCell& c : result.cells) {
    if (find_summary(out, c.model, c.ratio)) continue;
    SweepSummary s{c.model, c.ratio, 0, 0, 0};
    std::vector<double> values;
    for (const SweepCell& d : result.cells)
      if (d.model == c.model && d.ratio == c.ratio) values.push_back(100 * d.accuracy);
    s.seeds = values.size();
    for (double v : values) s.mean += v / static_cast<double>(values.size());
    if (values.size() > 1) {
      double squares = 0;
      for (double v : values) squares += (v - s.mean) * (v - s.mean);
      s.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
    }
    out.push_back(s);
  }
  return out;
}

void write_sweep_report(const fs::path& out, const SweepResult& result, const SweepOptions& options,
                        const SweepContext& context) {
  const std::vector<SweepSummary> summary = summarise_sweep(result);
  const TrainOptions& t = options.train;
  // table1.md
  std::string md = "# Table 1: accuracy against the labelled ratio\n\n";
  md += "Data `" + context.data + "`, split `" + context.split +
        "`: " + std::to_string(context.train_images) + " training images (a share " +
        format("%g", t.validation_share) + " of them held back for validation), " +
        std::to_string(context.test_images) +
        " test images scored with the Cornell metric (top-1, IoU > 0.25, angle within 30 "
        "degrees) from each cell's best-on-validation checkpoint.\n\n";
  md += "Budget per run: phase 1 " + std::to_string(t.pretrain_epochs) +
        " epochs once per seed (shared by the cascades), phase 2 " +
        std::to_string(t.grasp_epochs) + " epochs of " +
        (t.grasp_batches_per_epoch > 0 ? std::to_string(t.grasp_batches_per_epoch) + " batches"
                                       : std::string("one pass")) +
        " of " + std::to_string(t.batch_size) + ", crop " +
        std::to_string(t.sample.crop.crop_size) + " to " +
        std::to_string(t.sample.crop.output_size > 0 ? t.sample.crop.output_size
                                                     : t.sample.crop.crop_size) +
        (t.sample.crop.random_rotate ? ", augmented" : "") + ", learning rate schedule " +
        t.lr_schedule.to_string() + ".\n\n";
  const bool several = options.seeds > 1;
  md += several ? "Cells: mean ± sd over " + std::to_string(options.seeds) +
                      " seeds (%), the paper's figure in brackets where it gives one.\n\n"
                : "Cells: accuracy (%) with its Wilson 95 % interval, the paper's figure in "
                  "brackets where it gives one.\n\n";
  md += "| model |";
  for (double r : options.ratios) md += format(" %g |", r);
  md += "\n| --- |";
  for (std::size_t i = 0; i < options.ratios.size(); ++i) md += " --- |";
  md += "\n";
  for (const std::string& model : options.models) {
    md += "| " + model + " |";
    for (double r : options.ratios) {
      const SweepSummary* s = find_summary(summary, model, r);
      std::string cell = " — ";
      if (s && several) {
        cell = format(" %.1f ± %.1f", s->mean, s->sd);
      } else if (const SweepCell* c = find_cell(result, model, r)) {
        cell = format(" %.1f (%.1f–%.1f)", 100 * c->accuracy, 100 * c->ci_low, 100 * c->ci_high);
      }
      if (const std::optional<double> paper = paper_accuracy(model, r))
        cell += format(" [%.1f]", *paper);
      md += cell + " |";
    }
    md += "\n";
  }
  md += "\nThe paper also reports RGGCNN at 85.4–89.9 % over the ratios and GGCNN at 73.0 %.\n\n";
  md += "Wall time per cell (phase 2 and scoring, minutes; phase 1 per seed:";
  for (const auto& [seed, seconds] : result.pretrain_seconds)
    md += format(" %.1f", seconds / 60) + " (seed " + std::to_string(seed) + ")";
  md += "):\n\n| model | ratio | seed | labelled images | best val accuracy | minutes |\n";
  md += "| --- | --- | --- | --- | --- | --- |\n";
  for (const SweepCell& c : result.cells)
    md += "| " + c.model + format(" | %g | %.0f | ", c.ratio, static_cast<double>(c.seed)) +
          std::to_string(c.labelled_images) +
          (c.best_val_accuracy >= 0 ? format(" | %.1f %%", 100 * c.best_val_accuracy)
                                    : std::string(" | —")) +
          format(" | %.1f |\n", c.seconds / 60);
  write_text_atomically(out / "table1.md", md);

  // table1.json
  json cells = json::array(), summaries = json::array(), pretrain = json::array();
  for (const SweepCell& c : result.cells) cells.push_back(json::parse(sweep_cell_json(c)));
  for (const SweepSummary& s : summary) {
    const std::optional<double> paper = paper_accuracy(s.model, s.ratio);
    summaries.push_back({{"model", s.model},
                         {"ratio", s.ratio},
                         {"seeds", s.seeds},
                         {"mean_percent", s.mean},
                         {"sd_percent", s.sd},
                         {"paper_percent", paper ? json(*paper) : json()}});
  }
  for (const auto& [seed, seconds] : result.pretrain_seconds)
    pretrain.push_back({{"seed", seed}, {"seconds", seconds}});
  const json table{{"data", context.data},
                   {"split", context.split},
                   {"train_images", context.train_images},
                   {"test_images", context.test_images},
                   {"train_options", json::parse(options_json(t))},
                   {"pretrain", pretrain},
                   {"cells", cells},
                   {"summary", summaries}};
  write_text_atomically(out / "table1.json", table.dump(2) + "\n");

  // table1.png
  std::vector<io::Series> series;
  for (const std::string& model : options.models) {
    io::Series s;
    s.label = model;
    for (double r : options.ratios) {
      const SweepSummary* m = find_summary(summary, model, r);
      if (!m) continue;
      s.x.push_back(r);
      s.y.push_back(m->mean);
      double low = m->mean - m->sd, high = m->mean + m->sd;
      if (const SweepCell* c = several ? nullptr : find_cell(result, model, r))
        low = 100 * c->ci_low, high = 100 * c->ci_high;
      s.y_low.push_back(low);
      s.y_high.push_back(high);
    }
    if (!s.x.empty()) series.push_back(s);
  }
  io::Series paper;
  paper.label = "rggcnn2 (paper)";
  paper.markers_only = true;
  for (double r : options.ratios)
    if (const std::optional<double> p = paper_accuracy("rggcnn2", r)) {
      paper.x.push_back(r);
      paper.y.push_back(*p);
    }
  if (!paper.x.empty()) series.push_back(paper);
  const cv::Mat chart = io::draw_line_chart(
      series, {"Cornell accuracy against the labelled ratio" +
                   std::string(several ? " (mean, error bars ±1 sd)" : " (95% Wilson CI)"),
               "labelled ratio", "accuracy (%)", 800, 500});
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", chart, png))
    throw FileError((out / "table1.png").string(), "cannot encode the chart");
  write_atomically(out / "table1.png", [&](std::ostream& stream) {
    stream.write(reinterpret_cast<const char*>(png.data()),
                 static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace vqgrasp::train
