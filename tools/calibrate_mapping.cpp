// calibrate_mapping: fits the camera-to-robot grasp mapping from observation CSV files (the
// paper's affine T_m by sparse least squares with its rank report, and the rigid fit), writes
// them as YAML with a residual table per observation; `synthesize` writes synthetic observations.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tool_app.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"
#include "vqgrasp/support/error.hpp"

namespace {
namespace kin = vqgrasp::kinematics;
using nlohmann::json;

constexpr double kDegrees = 180.0 / M_PI;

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

// The mappings compared, in table order.
struct Candidate {
  std::string name;
  kin::GraspMapping mapping;
};

json rms_json(const std::vector<kin::MappingResidual>& residuals) {
  const kin::MappingResidual r = kin::rms(residuals);
  return {{"position_m", r.position_m}, {"orientation_deg", r.orientation_rad * kDegrees}};
}

void write_residual_table(
    const std::string& path, const std::vector<Candidate>& candidates,
    const std::vector<std::pair<std::string, std::vector<kin::Observation>>>& sets) {
  std::ofstream out(path);
  if (!out) throw vqgrasp::FileError(path, "cannot open for writing");
  out << "set,index";
  for (const Candidate& c : candidates)
    out << "," << c.name << "_position_mm," << c.name << "_orientation_deg";
  out << "\n" << std::fixed << std::setprecision(3);
  for (const auto& [set, observations] : sets) {
    std::vector<std::vector<kin::MappingResidual>> columns;
    for (const Candidate& c : candidates)
      columns.push_back(kin::mapping_residuals(c.mapping, observations));
    for (std::size_t i = 0; i < observations.size(); ++i) {
      out << set << "," << i;
      for (const auto& column : columns)
        out << "," << column[i].position_m * 1e3 << "," << column[i].orientation_rad * kDegrees;
      out << "\n";
    }
  }
  if (!out) throw vqgrasp::FileError(path, "write failed");
}

int run_fit(const FitArgs& args) {
  const std::vector<kin::Observation> fit = kin::read_observations(args.observations);
  std::vector<std::pair<std::string, std::vector<kin::Observation>>> sets{{"fit", fit}};
  if (!args.check.empty()) sets.emplace_back("check", kin::read_observations(args.check));

  const kin::LeastSquaresOptions options{args.rank_tolerance, parse_solver(args.solver)};
  const kin::AffineMapping affine = kin::fit_affine_mapping(fit, options);
  const kin::AffineMapping dense =
      kin::fit_affine_mapping(fit, {args.rank_tolerance, kin::LeastSquaresMethod::kDenseCod});
  const double check_difference = (affine.t - dense.t).cwiseAbs().maxCoeff();
  const kin::RigidMapping rigid = kin::fit_rigid_mapping(fit);
  const std::vector<Candidate> candidates{
      {"affine", affine}, {"rigid", rigid}, {"linear7x7", kin::fit_linear_mapping(fit, options)}};

  if (!args.output.empty()) kin::save_mapping(affine, args.output);
  if (!args.rigid_output.empty()) kin::save_mapping(rigid, args.rigid_output);
  if (!args.residuals.empty()) write_residual_table(args.residuals, candidates, sets);

  json undetermined = json::array();
  for (const kin::UndeterminedDirection& d : affine.undetermined)
    undetermined.push_back({{"description", d.description}, {"weights", d.weights}});
  json summary;
  for (const auto& [set, observations] : sets)
    for (const Candidate& c : candidates)
      summary[set][c.name] = rms_json(kin::mapping_residuals(c.mapping, observations));

  if (args.json) {
    json out{
        {"observations", fit.size()},
        {"solver", kin::method_name(affine.method)},
        {"rank", affine.rank},
        {"unknowns", affine.t.size()},
        {"undetermined", undetermined},
        {"dense_check_max_difference", check_difference},
        {"rigid",
         {{"yaw_offset_rad", rigid.yaw_offset},
          {"translation", {rigid.translation.x(), rigid.translation.y(), rigid.translation.z()}}}},
        {"rms", summary}};
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::cout << "observations " << fit.size() << ", solver " << kin::method_name(affine.method)
            << ", rank " << affine.rank << " of " << affine.t.size()
            << ", differs from the dense decomposition by at most " << check_difference << "\n";
  for (const kin::UndeterminedDirection& d : affine.undetermined)
    std::cout << "undetermined input direction (coefficients left at 0): " << d.description << "\n";
  std::cout << std::fixed << std::setprecision(3) << "rms residuals (mm, deg):\n";
  for (const auto& [set, observations] : sets)
    for (const Candidate& c : candidates) {
      const json& r = summary[set][c.name];
      std::cout << "  " << set << " " << c.name << " " << r["position_m"].get<double>() * 1e3 << " "
                << r["orientation_deg"].get<double>() << "\n";
    }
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
      ->check(CLI::PositiveNumber);
  synth_command->add_option("--seed", synth.seed, "random seed (1)");
  synth_command->add_option("--position-noise", synth.position_noise, "metres (0.002)");
  synth_command->add_option("--angle-noise", synth.angle_noise, "radians (0.01)");
  synth_command->add_option("--angles", synth.angles, "camera grasp angles a,b,... in radians");

  return vqgrasp::tools::run_tool(app, argc, argv, [&] {
    return fit_command->parsed() ? run_fit(fit) : run_synthesize(synth);
  });
}
