// Fitting and comparing the three grasp mappings, and the reports of the comparison.
#include "vqgrasp/kinematics/mapping_fit.hpp"

#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vqgrasp/kinematics/rigid_mapping.hpp"
#include "vqgrasp/support/units.hpp"

namespace vqgrasp::kinematics {
namespace {
using nlohmann::json;

json rms_json(const std::vector<MappingResidual>& residuals) {
  const MappingResidual r = rms(residuals);
  return {{"position_m", r.position_m}, {"orientation_deg", rad_to_deg(r.orientation_rad)}};
}
}  // namespace

MappingFit fit_mappings(const std::vector<Observation>& fit,
                        const std::optional<std::vector<Observation>>& check,
                        const LeastSquaresOptions& options) {
  MappingFit out;
  out.sets = {{"fit", fit}};
  if (check) out.sets.emplace_back("check", *check);
  out.affine = fit_affine_mapping(fit, options);
  const AffineMapping dense =
      fit_affine_mapping(fit, {options.rank_tolerance, LeastSquaresMethod::kDenseCod});
  out.dense_check_max_difference = (out.affine.t - dense.t).cwiseAbs().maxCoeff();
  out.rigid = fit_rigid_mapping(fit);
  out.candidates = {{"affine", out.affine},
                    {"rigid", out.rigid},
                    {"linear7x7", fit_linear_mapping(fit, options)}};
  return out;
}

std::string to_json(const MappingFit& fit) {
  json undetermined = json::array();
  for (const UndeterminedDirection& d : fit.affine.undetermined)
    undetermined.push_back({{"description", d.description}, {"weights", d.weights}});
  json summary;
  for (const auto& [set, observations] : fit.sets)
    for (const MappingCandidate& c : fit.candidates)
      summary[set][c.name] = rms_json(mapping_residuals(c.mapping, observations));
  const Eigen::Vector3d& t = fit.rigid.translation;
  return json{
      {"observations", fit.sets.front().second.size()},
      {"solver", method_name(fit.affine.method)},
      {"rank", fit.affine.rank},
      {"unknowns", fit.affine.t.size()},
      {"undetermined", undetermined},
      {"dense_check_max_difference", fit.dense_check_max_difference},
      {"rigid", {{"yaw_offset_rad", fit.rigid.yaw_offset}, {"translation", {t.x(), t.y(), t.z()}}}},
      {"rms", summary}}
      .dump();
}

std::string to_text(const MappingFit& fit) {
  std::ostringstream out;
  out << "observations " << fit.sets.front().second.size() << ", solver "
      << method_name(fit.affine.method) << ", rank " << fit.affine.rank << " of "
      << fit.affine.t.size() << ", differs from the dense decomposition by at most "
      << fit.dense_check_max_difference << "\n";
  for (const UndeterminedDirection& d : fit.affine.undetermined)
    out << "undetermined input direction (coefficients left at 0): " << d.description << "\n";
  out << std::fixed << std::setprecision(3) << "rms residuals (mm, deg):\n";
  for (const auto& [set, observations] : fit.sets)
    for (const MappingCandidate& c : fit.candidates) {
      const MappingResidual r = rms(mapping_residuals(c.mapping, observations));
      out << "  " << set << " " << c.name << " " << r.position_m * 1e3 << " "
          << rad_to_deg(r.orientation_rad) << "\n";
    }
  return out.str();
}

std::string residual_table(const MappingFit& fit) {
  std::ostringstream out;
  out << "set,index";
  for (const MappingCandidate& c : fit.candidates)
    out << "," << c.name << "_position_mm," << c.name << "_orientation_deg";
  out << "\n" << std::fixed << std::setprecision(3);
  for (const auto& [set, observations] : fit.sets) {
    std::vector<std::vector<MappingResidual>> columns;
    for (const MappingCandidate& c : fit.candidates)
      columns.push_back(mapping_residuals(c.mapping, observations));
    for (std::size_t i = 0; i < observations.size(); ++i) {
      out << set << "," << i;
      for (const auto& column : columns)
        out << "," << column[i].position_m * 1e3 << "," << rad_to_deg(column[i].orientation_rad);
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace vqgrasp::kinematics
