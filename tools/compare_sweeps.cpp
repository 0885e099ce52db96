// compare_sweeps: two sweep_ratios folders of the same cells run under different settings (a
// cheaper protocol against the full one, two binaries, two machines) compared image by image: per
// model, ratio and seed each one's accuracy on the test images both scored, the images only one
// gets right and McNemar's exact p, pooled over the folds both have finished and per fold, with
// the recorded options that differ; the same on the out-of-domain set where both sweeps' cells
// scored one. Prints Markdown; --out also writes it to a file.
#include <iostream>

#include "tool_app.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/ratio_sweep.hpp"
#include "vqgrasp/train/sweep_comparison.hpp"

int main(int argc, char** argv) {
  using namespace vqgrasp;
  CLI::App app{"Compare two sweep_ratios folders of the same cells image by image",
               "compare_sweeps"};
  std::string first, second, first_label, second_label, out;
  app.add_option("first", first, "the first sweep's --out folder")->required();
  app.add_option("second", second, "the second sweep's --out folder")->required();
  app.add_option("--first-label", first_label, "its name in the report (default: the folder)");
  app.add_option("--second-label", second_label, "its name in the report (default: the folder)");
  app.add_option("--out", out, "also write the Markdown report to this file");
  return tools::run_tool(app, argc, argv, [&] {
    const train::SweepResult a = train::read_sweep_folder(first),
                             b = train::read_sweep_folder(second);
    const std::vector<train::SettingsComparison> rows = train::compare_sweeps(a, b);
    if (rows.empty())
      throw Error(first + " and " + second +
                  " have no finished cell in common (model, ratio, seed and fold)");
    const train::SweepResult a_out = train::out_of_domain_view(a);
    train::OutOfDomainRows out_of_domain;
    if (!a_out.cells.empty()) {
      out_of_domain.set = a_out.cells.front().out_of_domain;
      out_of_domain.rows = train::compare_sweeps(a_out, train::out_of_domain_view(b));
    }
    const std::string md =
        train::comparison_markdown(rows, first_label.empty() ? first : first_label,
                                   second_label.empty() ? second : second_label, out_of_domain);
    if (!out.empty()) write_text_atomically(out, md);
    std::cout << md;
    return 0;
  });
}
