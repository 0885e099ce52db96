// calibrate_mapping: fits the camera-to-robot grasp mapping from observation CSV files (the
// paper's affine T_m by sparse least squares with its rank report, and the rigid fit), writes
// them as YAML with a residual table per observation; `synthesize` writes synthetic observations.
#include <iostream>
#include <optional>

#include "tool_app.hpp"
#include "vqgrasp/kinematics/mapping_fit.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace {
namespace kin = vqgrasp::kinematics;

struct FitArgs {
  std::string observations, check, output, rigid_output, residuals, solver = "auto";
  double rank_tolerance = 1e-9;
  bool json = false;
};

kin::LeastSquaresMethod parse_solver(const std::string& name) {
  if (name == "auto") return kin::LeastSquaresMethod::kAuto;
  if (name == "spqr") return kin::LeastSquaresMethod::kSuiteSparseQR;
  return kin::LeastSquaresMethod::kDenseCod;
}

int run_fit(const FitArgs& args) {
  const std::vector<kin::Observation> observations = kin::read_observations(args.observations);
  std::optional<std::vector<kin::Observation>> check;
  if (!args.check.empty()) check = kin::read_observations(args.check);
  const kin::MappingFit fit =
      kin::fit_mappings(observations, check, {args.rank_tolerance, parse_solver(args.solver)});

  if (!args.output.empty()) kin::save_mapping(fit.affine, args.output);
  if (!args.rigid_output.empty()) kin::save_mapping(fit.rigid, args.rigid_output);
  if (!args.residuals.empty())
    vqgrasp::write_text_atomically(args.residuals, kin::residual_table(fit));
  std::cout << (args.json ? kin::to_json(fit) + "\n" : kin::to_text(fit));
  return 0;
}

struct SynthArgs {
  std::string output;
  int positions = 10;
  std::uint64_t seed = 1;
  double position_noise = 0.002, angle_noise = 0.01;
  std::string angles;
};

int run_synthesize(const SynthArgs& args) {
  kin::SyntheticScene scene;
  scene.position_noise_m = args.position_noise;
  scene.angle_noise_rad = args.angle_noise;
  if (!args.angles.empty())
    scene.angles = vqgrasp::tools::parse_number_list(args.angles, "--angles");
  kin::write_observations(kin::synthesize_observations(scene, args.positions, args.seed),
                          args.output);
  std::cerr << "calibrate_mapping: wrote " << args.positions * scene.angles.size()
            << " observations to " << args.output << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fit the camera-to-robot grasp mapping from observations", "calibrate_mapping"};
  app.require_subcommand(1);

  FitArgs fit;
  CLI::App* fit_command = app.add_subcommand("fit", "fit T_m and the rigid mapping");
  fit_command->add_option("--observations", fit.observations, "CSV cx,cy,...,rqw to fit")
      ->required()
      ->check(CLI::ExistingFile);
  fit_command->add_option("--check", fit.check, "held-out CSV scored but not fitted")
      ->check(CLI::ExistingFile);
  fit_command->add_option("--output", fit.output, "write T_m (YAML)");
  fit_command->add_option("--rigid-output", fit.rigid_output, "write the rigid mapping (YAML)");
  fit_command->add_option("--residuals", fit.residuals, "write the residual table (CSV)");
  fit_command->add_option("--solver", fit.solver, "auto, spqr or dense")
      ->check(CLI::IsMember({"auto", "spqr", "dense"}));
  fit_command->add_option("--rank-tolerance", fit.rank_tolerance, "relative pivot tolerance");
  fit_command->add_flag("--json", fit.json, "print one JSON object");

  SynthArgs synth;
  CLI::App* synth_command =
      app.add_subcommand("synthesize", "write synthetic observations of a known camera");
  synth_command->add_option("--output", synth.output, "CSV to write")->required();
  synth_command->add_option("--positions", synth.positions, "grasp positions (10)")
      ->check(vqgrasp::tools::at_least(1));
  synth_command->add_option("--seed", synth.seed, "random seed (1)");
  synth_command->add_option("--position-noise", synth.position_noise, "metres (0.002)");
  synth_command->add_option("--angle-noise", synth.angle_noise, "radians (0.01)");
  synth_command->add_option("--angles", synth.angles, "camera grasp angles a,b,... in radians");

  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    return fit_command->parsed() ? run_fit(fit) : run_synthesize(synth);
  });
}
