// Sweep cells compared image by image, on hand-made cells with known outcomes: the pair counts
// and McNemar's p, a sweep folder read back (phase-1 folders skipped, sweep order, a misplaced or
// corrupt result named), two sweeps compared per fold and pooled with their differing options,
// and the Markdown report's rows.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "data/temp_dir.hpp"
#include "vqgrasp/grasp/metric.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/ratio_sweep.hpp"
#include "vqgrasp/train/sweep_comparison.hpp"

namespace vqgrasp::train {
namespace {
namespace fs = std::filesystem;

// A cell whose image i of `pattern` succeeded where pattern[i] is '1'; ids "01/pcd01<fold><i>".
SweepCell cell(const std::string& model, double ratio, int fold, const std::string& pattern,
               const std::string& options = "") {
  SweepCell c;
  c.model = model;
  c.ratio = ratio;
  c.seed = 1;
  c.fold = fold;
  c.images = pattern.size();
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    c.per_image.push_back(
        {"01/pcd01" + std::to_string(fold) + std::to_string(i), pattern[i] == '1'});
    c.successes += pattern[i] == '1';
  }
  c.accuracy = static_cast<double>(c.successes) / static_cast<double>(c.images);
  c.grasp_epochs = 20 + fold;
  c.seconds = 600;
  c.options = options;
  return c;
}

std::string expect_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(PairOutcomes, CountsEveryImageByIdAndTestsTheDiscordantOnes) {
  // First 1101100, second 1011000 (in another order): both on 0 and 3, only the first on 1 and
  // 4, only the second on 2, neither on 5 and 6.
  const SweepCell first = cell("ggcnn2", 0.3, 1, "1101100");
  SweepCell second = cell("ggcnn2", 0.3, 1, "1011000");
  std::swap(second.per_image[0], second.per_image[6]);
  const PairCounts p = pair_outcomes(first.per_image, second.per_image, "a", "b");
  EXPECT_EQ(p.images, 7u);
  EXPECT_EQ(p.both, 2u);
  EXPECT_EQ(p.only_first, 2u);
  EXPECT_EQ(p.only_second, 1u);
  EXPECT_EQ(p.neither, 2u);
  EXPECT_DOUBLE_EQ(p.p_value(), grasp::mcnemar_exact_p(2, 1));
  PairCounts sum = p;
  sum.add(p);
  EXPECT_EQ(sum.images, 14u);
  EXPECT_DOUBLE_EQ(sum.p_value(), grasp::mcnemar_exact_p(4, 2));

  const SweepCell shorter = cell("ggcnn2", 0.3, 1, "110110");
  EXPECT_NE(expect_error([&] {
              pair_outcomes(first.per_image, shorter.per_image, "a", "b");
            }).find("a and b scored different images (7 and 6)"),
            std::string::npos);
  SweepCell renamed = second;
  renamed.per_image[3].id = "10/pcd1005";
  EXPECT_NE(expect_error([&] {
              pair_outcomes(first.per_image, renamed.per_image, "a", "b");
            }).find("b did not score 01/pcd0113, which a scored"),
            std::string::npos);
}

TEST(ReadSweepFolder, ReadsEveryFinishedCellInSweepOrderAndNamesABadOne) {
  const data::testing::TempDir dir;
  const fs::path out = dir.path() / "sweep";
  const std::vector<SweepCell> cells = {
      cell("rggcnn2", 0.3, 2, "101"), cell("ggcnn2", 0.3, 2, "111"), cell("ggcnn2", 0.3, 1, "000")};
  for (const SweepCell& c : cells)
    dir.write(
        fs::relative(cell_folder(out, c.model, c.ratio, c.seed, c.fold) / "result.json", dir.path())
            .string(),
        sweep_cell_json(c));
  dir.write("sweep/pretrain-seed1-fold1/result.json", R"({"seed": 1, "fold": 1, "seconds": 300})");
  dir.write("sweep/ggcnn2-ratio0.5-seed1-fold1/history.json", "[]");  // a cell under way
  dir.write("sweep/table1.md", "# report\n");
  const SweepResult read = read_sweep_folder(out);
  ASSERT_EQ(read.cells.size(), 3u);  // fold 1 first; within fold 2 ggcnn2 before rggcnn2
  EXPECT_EQ(read.cells[0].fold, 1);
  EXPECT_EQ(read.cells[1].model, "ggcnn2");
  EXPECT_EQ(read.cells[2].model, "rggcnn2");
  EXPECT_EQ(read.cells[2].per_image.size(), 3u);
  EXPECT_EQ(read.cells[2].successes, 2u);

  EXPECT_NE(expect_error([&] { read_sweep_folder(dir.path() / "missing"); }).find("missing"),
            std::string::npos);
  fs::create_directories(dir.path() / "empty");
  EXPECT_NE(expect_error([&] {
              read_sweep_folder(dir.path() / "empty");
            }).find("holds no finished sweep cell"),
            std::string::npos);
  // Fold 1's result copied into fold 2's folder of another ratio: named, never read as that cell.
  dir.write("sweep/ggcnn2-ratio1-seed1-fold2/result.json", sweep_cell_json(cells[2]));
  const std::string misplaced = expect_error([&] { read_sweep_folder(out); });
  EXPECT_NE(misplaced.find("ggcnn2-ratio1-seed1-fold2/result.json"), std::string::npos);
  EXPECT_NE(misplaced.find("is the result of cell ggcnn2-ratio0.3-seed1-fold1"), std::string::npos);
  dir.write("sweep/ggcnn2-ratio1-seed1-fold2/result.json", R"({"model": "ggcnn2")");
  EXPECT_NE(expect_error([&] { read_sweep_folder(out); }).find("not a sweep cell result"),
            std::string::npos);
}

TEST(CompareSweeps, PairsTheCellsBothFinishedPerFoldAndPooled) {
  const std::string cheap =
      R"({"crop": {"crop_size": 300, "output_size": 224}, "patience": 10, "seed": 1})";
  const std::string full =
      R"({"crop": {"crop_size": 300, "output_size": 300}, "patience": 0, "seed": 1})";
  SweepResult first, second;
  first.cells = {cell("ggcnn2", 0.3, 1, "1100", cheap), cell("rggcnn2", 0.3, 1, "1000", cheap),
                 cell("ggcnn2", 0.3, 2, "0110", cheap), cell("ggcnn2", 0.5, 1, "1111", cheap)};
  second.cells = {cell("ggcnn2", 0.3, 2, "0011", full), cell("ggcnn2", 0.3, 1, "1010", full),
                  cell("rggcnn2", 0.3, 1, "1000")};  // options not recorded
  const std::vector<SettingsComparison> per_fold = compare_sweeps(first, second);
  ASSERT_EQ(per_fold.size(), 3u);  // ggcnn2 at 0.5 has no counterpart
  EXPECT_EQ(per_fold[0].folds, std::vector<int>{1});
  EXPECT_EQ(per_fold[0].pairs.only_first, 1u);   // image 1
  EXPECT_EQ(per_fold[0].pairs.only_second, 1u);  // image 2
  EXPECT_EQ(per_fold[1].model, "rggcnn2");
  EXPECT_EQ(per_fold[1].pairs.both, 1u);
  ASSERT_EQ(per_fold[1].differing_options.size(), 1u);
  EXPECT_EQ(per_fold[1].differing_options[0], "options not recorded in the second sweep's cell");
  EXPECT_EQ(per_fold[0].differing_options,
            (std::vector<std::string>{"crop.output_size: 224 / 300", "patience: 10 / 0"}));

  const std::vector<SettingsComparison> pooled = pool_comparisons(per_fold);
  ASSERT_EQ(pooled.size(), 2u);
  const SettingsComparison& g = pooled[0];
  EXPECT_EQ(g.model, "ggcnn2");
  EXPECT_EQ(g.folds, (std::vector<int>{1, 2}));
  EXPECT_EQ(g.pairs.images, 8u);
  EXPECT_EQ(g.first_successes(), 4u);
  EXPECT_EQ(g.second_successes(), 4u);
  EXPECT_EQ(g.pairs.only_first, 2u);   // fold 1 image 1, fold 2 image 1
  EXPECT_EQ(g.pairs.only_second, 2u);  // fold 1 image 2, fold 2 image 3
  EXPECT_EQ(g.pairs.both + g.pairs.only_first + g.pairs.only_second + g.pairs.neither, 8u);
  EXPECT_DOUBLE_EQ(g.pairs.p_value(), 1.0);
  EXPECT_EQ(g.first_epochs, 21 + 22);
  EXPECT_EQ(g.differing_options.size(), 2u);  // each named once over the two folds

  const std::string md = comparison_markdown(per_fold, "cut", "full");
  EXPECT_NE(md.find("| ggcnn2 | 0.3 | 1 | 1, 2 | 8 | 50.0 % (21.5-78.5), 4 | 50.0 % (21.5-78.5), 4 "
                    "| 2 / 2 | 1 | 43 / 43 | 20.0 / 20.0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- ggcnn2 at ratio 0.3, seed 1: crop.output_size: 224 / 300; patience: 10 / 0"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| only cut / only full |"), std::string::npos) << md;
  EXPECT_EQ(md.find("Out of domain"), std::string::npos) << md;
  // The same cells out of domain, in a section of their own.
  SweepResult first_out, second_out;
  first_out.cells = {cell("ggcnn2", 0.3, 1, "111", cheap), cell("ggcnn2", 0.3, 2, "110", cheap)};
  second_out.cells = {cell("ggcnn2", 0.3, 1, "100", full), cell("ggcnn2", 0.3, 2, "000", full)};
  const std::string both = comparison_markdown(
      per_fold, "cut", "full", {"jacquard_samples", compare_sweeps(first_out, second_out)});
  const std::size_t section = both.find("## Out of domain: every image of `jacquard_samples`");
  ASSERT_NE(section, std::string::npos) << both;
  EXPECT_EQ(both.substr(0, md.size()), md);
  EXPECT_NE(
      both.find("| ggcnn2 | 0.3 | 1 | 1, 2 | 6 | 83.3 % (43.6-97.0), 5 | 16.7 % (3.0-56.4), 1 "
                "| 4 / 0 | 0.12 |",
                section),
      std::string::npos)
      << both;

  second.cells[1].per_image.pop_back();
  second.cells[1].images = 3;
  EXPECT_NE(expect_error([&] { compare_sweeps(first, second); })
                .find("the first sweep's ggcnn2-ratio0.3-seed1-fold1 and the second sweep's "
                      "ggcnn2-ratio0.3-seed1-fold1 scored different images (4 and 3)"),
            std::string::npos);
}

}  // namespace
}  // namespace vqgrasp::train
