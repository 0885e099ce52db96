// Saving, loading, applying and scoring grasp mappings of either kind.
#include "vqgrasp/kinematics/mapping_file.hpp"

#include <cmath>
#include <opencv2/core/eigen.hpp>

#include "file_storage.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {

const char* mapping_kind(const GraspMapping& mapping) {
  return std::holds_alternative<AffineMapping>(mapping) ? "affine" : "rigid";
}

Vector7d apply_mapping(const GraspMapping& mapping, const Vector7d& camera) {
  return std::visit([&camera](const auto& m) { return m.apply(camera); }, mapping);
}

namespace {
cv::Mat to_cv(const Eigen::MatrixXd& m) {
  cv::Mat out;
  cv::eigen2cv(m, out);
  return out;
}

Eigen::MatrixXd to_eigen(const cv::Mat& m) {
  Eigen::MatrixXd out;
  cv::cv2eigen(m, out);
  return out;
}
}  // namespace

void save_mapping(const GraspMapping& mapping, const std::string& path) {
  cv::FileStorage fs = detail::open_for_writing(path);
  fs << "kind" << mapping_kind(mapping);
  if (const auto* affine = std::get_if<AffineMapping>(&mapping)) {
    fs << "T_m" << to_cv(affine->t);
    fs << "inputs"
       << "[";
    for (Eigen::Index j = 0; j < affine->t.cols(); ++j) fs << affine_input_names()[j];
    fs << "]";
    fs << "rank" << static_cast<int>(affine->rank);
    fs << "unknowns" << static_cast<int>(affine->t.size());
    fs << "solver" << method_name(affine->method);
    fs << "undetermined"
       << "[";
    for (const UndeterminedDirection& d : affine->undetermined)
      fs << "{"
         << "description" << d.description << "weights" << d.weights << "}";
    fs << "]";
  } else {
    const auto& rigid = std::get<RigidMapping>(mapping);
    fs << "rotation" << to_cv(rigid.rotation);
    fs << "translation" << to_cv(rigid.translation);
    fs << "yaw_offset" << rigid.yaw_offset;
  }
}

GraspMapping load_mapping(const std::string& path) {
  return detail::with_file_errors(path, [&]() -> GraspMapping {
    cv::FileStorage fs = detail::open_for_reading(path);
    const std::string kind = detail::required(fs, path, "kind").string();
    if (kind == "affine") {
      AffineMapping m;
      const cv::Mat t = detail::required_matrix(fs, path, "T_m", 7, 0);
      if (t.cols != 7 && t.cols != 8) throw FileError(path, "T_m must be 7x7 or 7x8");
      m.t = to_eigen(t);
      m.rank = detail::required_integer(fs, path, "rank", 0, static_cast<int>(m.t.size()));
      m.method = fs["solver"].string() == method_name(LeastSquaresMethod::kSuiteSparseQR)
                     ? LeastSquaresMethod::kSuiteSparseQR
                     : LeastSquaresMethod::kDenseCod;
      for (const cv::FileNode& node : fs["undetermined"]) {
        if (!node.isMap()) throw FileError(path, "an entry of 'undetermined' is not a map");
        UndeterminedDirection d;
        node["description"] >> d.description;
        node["weights"] >> d.weights;
        m.undetermined.push_back(d);
      }
      return m;
    }
    if (kind == "rigid") {
      RigidMapping m;
      m.rotation = to_eigen(detail::required_matrix(fs, path, "rotation", 3, 3));
      m.translation = to_eigen(detail::required_matrix(fs, path, "translation", 3, 1));
      m.yaw_offset = detail::required_real(fs, path, "yaw_offset");
      if ((m.rotation.transpose() * m.rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
          m.rotation.determinant() < 0)
        throw FileError(path, "rotation is not a rotation matrix");
      return m;
    }
    throw FileError(path, "kind '" + kind + "' is neither 'affine' nor 'rigid'");
  });
}

std::vector<MappingResidual> mapping_residuals(const GraspMapping& mapping,
                                               const std::vector<Observation>& observations) {
  std::vector<MappingResidual> out;
  out.reserve(observations.size());
  for (const Observation& o : observations) {
    const Pose predicted = from_vector7(apply_mapping(mapping, o.camera));
    const Pose observed = from_vector7(o.robot);
    out.push_back(MappingResidual{(predicted.position - observed.position).norm(),
                                  grasp_orientation_error(predicted.rotation, observed.rotation)});
  }
  return out;
}

MappingResidual rms(const std::vector<MappingResidual>& residuals) {
  MappingResidual out;
  if (residuals.empty()) return out;
  for (const MappingResidual& r : residuals) {
    out.position_m += r.position_m * r.position_m;
    out.orientation_rad += r.orientation_rad * r.orientation_rad;
  }
  const double n = static_cast<double>(residuals.size());
  return MappingResidual{std::sqrt(out.position_m / n), std::sqrt(out.orientation_rad / n)};
}

}  // namespace vqgrasp::kinematics
