// Fitting and applying the (affine) 7-vector mapping of the paper by stacked sparse least squares.
#include "vqgrasp/kinematics/affine_mapping.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {

const std::vector<std::string>& affine_input_names() {
  static const std::vector<std::string> names{"cx", "cy", "cz", "cqx", "cqy", "cqz", "cqw", "1"};
  return names;
}

namespace {

// Input-space directions spanned by the rows of the null-space vectors reshaped to 7 x inputs.
std::vector<UndeterminedDirection> input_directions(const Eigen::MatrixXd& null_space, int inputs) {
  std::vector<UndeterminedDirection> out;
  if (null_space.cols() == 0) return out;
  Eigen::MatrixXd rows(7 * null_space.cols(), inputs);
  for (Eigen::Index k = 0; k < null_space.cols(); ++k)
    rows.middleRows(7 * k, 7) =
        Eigen::Map<const Eigen::MatrixXd>(null_space.col(k).data(), 7, inputs);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma(i) <= 1e-6 * sigma(0)) break;
    Eigen::VectorXd w = svd.matrixV().col(i);
    Eigen::Index largest = 0;
    w.cwiseAbs().maxCoeff(&largest);
    if (w(largest) < 0) w = -w;
    UndeterminedDirection d;
    d.weights.assign(w.data(), w.data() + w.size());
    for (int j = 0; j < inputs; ++j) {
      const double magnitude = std::abs(w(j));
      if (magnitude < 0.05) continue;
      char term[64];
      if (std::abs(magnitude - 1.0) < 1e-6)
        std::snprintf(term, sizeof term, "%s", affine_input_names()[j].c_str());
      else
        std::snprintf(term, sizeof term, "%.2f*%s", magnitude, affine_input_names()[j].c_str());
      if (d.description.empty())
        d.description = std::string(w(j) < 0 ? "-" : "") + term;
      else
        d.description += std::string(w(j) < 0 ? " - " : " + ") + term;
    }
    out.push_back(d);
  }
  return out;
}

AffineMapping fit(const std::vector<Observation>& observations, const LeastSquaresOptions& options,
                  int inputs) {
  if (observations.empty()) throw ValueError("fitting a mapping needs at least one observation");
  const Eigen::Index n = static_cast<Eigen::Index>(observations.size());
  // Row 7 i + r of the system is output r of observation i; unknown 7 j + r is T(r, j).
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd b(7 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::VectorXd c(inputs);
    c.head(7) = observations[i].camera;
    if (inputs == 8) c(7) = 1.0;
    for (int r = 0; r < 7; ++r) {
      b(7 * i + r) = observations[i].robot(r);
      for (int j = 0; j < inputs; ++j)
        if (c(j) != 0.0) entries.emplace_back(7 * i + r, 7 * j + r, c(j));
    }
  }
  Eigen::SparseMatrix<double> a(7 * n, 7 * inputs);
  a.setFromTriplets(entries.begin(), entries.end());
  const LeastSquaresSolution s = solve_min_norm(a, b, options);
  AffineMapping m;
  m.t = Eigen::Map<const Eigen::MatrixXd>(s.x.data(), 7, inputs);
  m.rank = s.rank;
  m.method = s.method;
  m.undetermined = input_directions(s.null_space, inputs);
  return m;
}

}  // namespace

Vector7d AffineMapping::apply(const Vector7d& camera) const {
  Vector7d out;
  if (t.cols() == 8)
    out = t.leftCols(7) * camera + t.col(7);
  else
    out = t * camera;
  return to_vector7(from_vector7(out));
}

AffineMapping fit_affine_mapping(const std::vector<Observation>& observations,
                                 const LeastSquaresOptions& options) {
  return fit(observations, options, 8);
}

AffineMapping fit_linear_mapping(const std::vector<Observation>& observations,
                                 const LeastSquaresOptions& options) {
  return fit(observations, options, 7);
}

}  // namespace vqgrasp::kinematics
