// Two cells' outcomes paired image by image, and two sweeps of the same cells compared.
#include "vqgrasp/train/sweep_comparison.hpp"

#include <algorithm>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::train {
using nlohmann::json;

void PairCounts::add(const PairCounts& other) {
  images += other.images;
  both += other.both;
  only_first += other.only_first;
  only_second += other.only_second;
  neither += other.neither;
}

double PairCounts::p_value() const {
  return grasp::mcnemar_exact_p(static_cast<int>(only_first), static_cast<int>(only_second));
}

PairCounts pair_outcomes(const std::vector<ImageOutcome>& first,
                         const std::vector<ImageOutcome>& second, const std::string& first_name,
                         const std::string& second_name) {
  std::map<std::string, bool> second_success;
  for (const ImageOutcome& o : second) second_success[o.id] = o.success;
  if (second_success.size() != first.size())
    throw ValueError("sweep: " + first_name + " and " + second_name + " scored different images (" +
                     std::to_string(first.size()) + " and " + std::to_string(second.size()) + ")");
  PairCounts p;
  for (const ImageOutcome& o : first) {
    const auto it = second_success.find(o.id);
    if (it == second_success.end())
      throw ValueError("sweep: " + second_name + " did not score " + o.id + ", which " +
                       first_name + " scored");
    ++p.images;
    if (o.success && it->second) ++p.both;
    if (o.success && !it->second) ++p.only_first;
    if (!o.success && it->second) ++p.only_second;
    if (!o.success && !it->second) ++p.neither;
  }
  return p;
}

namespace {
// Every leaf of `j` under its dotted key ("crop.output_size").
void flatten(const json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (!j.is_object()) {
    out[prefix] = j.dump();
    return;
  }
  for (const auto& [key, value] : j.items())
    flatten(value, prefix.empty() ? key : prefix + "." + key, out);
}

std::vector<std::string> options_difference(const SweepCell& first, const SweepCell& second) {
  if (first.options.empty() || second.options.empty())
    return {std::string("options not recorded in the ") +
            (first.options.empty()
                 ? (second.options.empty() ? "cells of either sweep" : "first sweep's cell")
                 : "second sweep's cell")};
  std::map<std::string, std::string> a, b;
  flatten(json::parse(first.options), "", a);
  flatten(json::parse(second.options), "", b);
  for (const auto& [key, value] : b) a.emplace(key, "(none)");
  std::vector<std::string> out;
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    const std::string other = it == b.end() ? "(none)" : it->second;
    if (value != other) out.push_back(key + ": " + value + " / " + other);
  }
  return out;
}
}  // namespace

std::vector<SettingsComparison> compare_sweeps(const SweepResult& first,
                                               const SweepResult& second) {
  std::vector<SettingsComparison> out;
  for (const SweepCell& a : first.cells)
    for (const SweepCell& b : second.cells) {
      if (a.model != b.model || !same_ratio(a.ratio, b.ratio) || a.seed != b.seed ||
          a.fold != b.fold)
        continue;
      SettingsComparison row;
      row.model = a.model;
      row.ratio = a.ratio;
      row.seed = a.seed;
      row.folds = {a.fold};
      const std::string name = cell_folder({}, a.model, a.ratio, a.seed, a.fold).string();
      row.pairs = pair_outcomes(a.per_image, b.per_image, "the first sweep's " + name,
                                "the second sweep's " + name);
      row.first_epochs = a.grasp_epochs;
      row.second_epochs = b.grasp_epochs;
      row.first_seconds = a.seconds;
      row.second_seconds = b.seconds;
      row.differing_options = options_difference(a, b);
      out.push_back(std::move(row));
    }
  return out;
}

std::vector<SettingsComparison> pool_comparisons(const std::vector<SettingsComparison>& per_fold) {
  std::vector<SettingsComparison> out;
  for (const SettingsComparison& f : per_fold) {
    auto it = std::find_if(out.begin(), out.end(), [&](const SettingsComparison& row) {
      return row.model == f.model && same_ratio(row.ratio, f.ratio) && row.seed == f.seed;
    });
    if (it == out.end()) {
      it = out.insert(out.end(), SettingsComparison());
      it->model = f.model;
      it->ratio = f.ratio;
      it->seed = f.seed;
    }
    it->folds.insert(it->folds.end(), f.folds.begin(), f.folds.end());
    it->first_epochs += f.first_epochs;
    it->second_epochs += f.second_epochs;
    it->first_seconds += f.first_seconds;
    it->second_seconds += f.second_seconds;
    it->pairs.add(f.pairs);
    for (const std::string& d : f.differing_options)
      if (std::find(it->differing_options.begin(), it->differing_options.end(), d) ==
          it->differing_options.end())
        it->differing_options.push_back(d);
  }
  return out;
}

namespace {
std::string percent(std::size_t successes, std::size_t images) {
  const grasp::Interval ci =
      grasp::wilson_interval(static_cast<int>(successes), static_cast<int>(images));
  std::ostringstream s;
  s << std::fixed << std::setprecision(1)
    << (images ? 100.0 * static_cast<double>(successes) / static_cast<double>(images) : 0.0)
    << " % (" << 100 * ci.low << "-" << 100 * ci.high << "), " << successes;
  return s.str();
}

std::string fold_list(const std::vector<int>& folds) {
  std::string text;
  for (int f : folds) text += (text.empty() ? "" : ", ") + std::to_string(f);
  return text;
}

std::string row_text(const SettingsComparison& r) {
  std::ostringstream s;
  s << "| " << r.model << " | " << r.ratio << " | " << r.seed << " | " << fold_list(r.folds)
    << " | " << r.pairs.images << " | " << percent(r.first_successes(), r.pairs.images) << " | "
    << percent(r.second_successes(), r.pairs.images) << " | " << r.pairs.only_first << " / "
    << r.pairs.only_second << " | " << std::setprecision(2) << r.pairs.p_value() << " | "
    << r.first_epochs << " / " << r.second_epochs << " | " << std::fixed << std::setprecision(1)
    << r.first_seconds / 60 << " / " << r.second_seconds / 60 << " |\n";
  return s.str();
}
}  // namespace

std::string comparison_markdown(const std::vector<SettingsComparison>& per_fold,
                                const std::string& first_label, const std::string& second_label,
                                const OutOfDomainRows& out_of_domain) {
  const std::string header =
      "| model | ratio | seed | folds | images | " + first_label + " | " + second_label +
      " | only " + first_label + " / only " + second_label +
      " | McNemar p | phase-2 epochs | minutes of phase 2 |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  const std::vector<SettingsComparison> pooled = pool_comparisons(per_fold);
  std::string md = "# " + first_label + " against " + second_label + ", image by image\n\n" +
                   "The cells both sweeps have finished, paired on the test images each scored " +
                   "(accuracy with its Wilson 95 % interval, then the successes). Pooled over " +
                   "the folds:\n\n" + header;
  for (const SettingsComparison& r : pooled) md += row_text(r);
  md += "\nRecorded options that differ (" + first_label + " / " + second_label + "):\n\n";
  for (const SettingsComparison& r : pooled) {
    std::string list;
    for (const std::string& d : r.differing_options) list += (list.empty() ? "" : "; ") + d;
    std::ostringstream line;
    line << "- " << r.model << " at ratio " << r.ratio << ", seed " << r.seed << ": "
         << (list.empty() ? "none" : list) << "\n";
    md += line.str();
  }
  md += "\nPer fold:\n\n" + header;
  for (const SettingsComparison& r : per_fold) md += row_text(r);
  if (out_of_domain.rows.empty()) return md;
  md += "\n## Out of domain: every image of `" + out_of_domain.set +
        "`\n\nThe same cells' checkpoints scored on every image of the out-of-domain set (the "
        "same images for every fold's model, so each counts once per fold), paired the same "
        "way. Pooled over the folds:\n\n" +
        header;
  for (const SettingsComparison& r : pool_comparisons(out_of_domain.rows)) md += row_text(r);
  md += "\nPer fold:\n\n" + header;
  for (const SettingsComparison& r : out_of_domain.rows) md += row_text(r);
  return md;
}

}  // namespace vqgrasp::train
