// The paper's affine T_m and the rigid fit on synthetic (pi, 0, theta) observations from a known
// camera-to-robot transform plus noise: both predict held-out poses within the noise, the rank
// report names what the observations never excite, the 7x7 form cannot translate; files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "support/scratch_folder.hpp"
#include "vqgrasp/kinematics/mapping_file.hpp"
#include "vqgrasp/kinematics/synthetic_observations.hpp"
#include "vqgrasp/support/config.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {

class Mapping : public ::testing::Test {
 protected:
  SyntheticScene scene;
  std::vector<Observation> fit = synthesize_observations(scene, 10, 1);
  std::vector<Observation> held_out = synthesize_observations(scene, 25, 2);
  // A noisy camera position of noise sigma per axis maps to a robot error of rms sigma*sqrt(3).
  double position_noise_rms() const { return scene.position_noise_m * std::sqrt(3.0); }
};

TEST_F(Mapping, SyntheticObservationsHaveThePaperForm) {
  ASSERT_EQ(fit.size(), 40u);
  for (const Observation& o : fit) {
    EXPECT_NEAR(o.camera(5), 0.0, 1e-12);
    EXPECT_NEAR(o.camera(6), 0.0, 1e-12);
    EXPECT_NEAR(from_vector7(o.robot).rotation(2, 2), -1.0, 1e-12);
  }
}

TEST_F(Mapping, AffinePredictsHeldOutPosesWithinTheNoise) {
  const AffineMapping m = fit_affine_mapping(fit);
  const MappingResidual e = rms(mapping_residuals(m, held_out));
  EXPECT_LT(e.position_m, 2.0 * position_noise_rms()) << e.position_m;
  EXPECT_LT(e.orientation_rad, 2.0 * scene.angle_noise_rad) << e.orientation_rad;
}

TEST_F(Mapping, RigidPredictsHeldOutPosesWithinTheNoise) {
  const RigidMapping m = fit_rigid_mapping(fit);
  const MappingResidual e = rms(mapping_residuals(m, held_out));
  EXPECT_LT(e.position_m, 1.5 * position_noise_rms()) << e.position_m;
  EXPECT_LT(e.orientation_rad, 1.5 * scene.angle_noise_rad) << e.orientation_rad;
  EXPECT_LT(rotation_angle_between(m.rotation, scene.camera_rotation), 0.02);
  EXPECT_LT((m.translation - scene.camera_position).norm(), 0.01);
  EXPECT_NEAR(fold_grasp_angle(m.yaw_offset - scene.yaw_offset()), 0.0, 0.01);
}

TEST_F(Mapping, NoiseFreeFitsRecoverTheTransformExactly) {
  scene.position_noise_m = 0.0;
  scene.angle_noise_rad = 0.0;
  const auto exact = synthesize_observations(scene, 10, 1);
  const auto check = synthesize_observations(scene, 5, 9);
  const MappingResidual affine = rms(mapping_residuals(fit_affine_mapping(exact), check));
  const MappingResidual rigid = rms(mapping_residuals(fit_rigid_mapping(exact), check));
  EXPECT_LT(affine.position_m, 1e-9);
  EXPECT_LT(affine.orientation_rad, 1e-7);
  EXPECT_LT(rigid.position_m, 1e-9);
  EXPECT_LT(rigid.orientation_rad, 1e-7);
}

TEST_F(Mapping, RankReportNamesTheUnexcitedQuaternionComponents) {
  const AffineMapping m = fit_affine_mapping(fit);
  EXPECT_EQ(m.rank, 7 * 6);
  ASSERT_EQ(m.undetermined.size(), 2u);
  std::vector<std::string> names;
  for (const auto& d : m.undetermined) names.push_back(d.description);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"cqw", "cqz"}));
  // Minimum norm: nothing is put on the undetermined inputs.
  EXPECT_LT(m.t.col(5).norm() + m.t.col(6).norm(), 1e-12);
}

TEST_F(Mapping, PlanarObservationsReportAPositionCombination) {
  scene.max_object_height = 0.0;  // every grasp centre on the table plane
  scene.position_noise_m = 0.0;
  const AffineMapping m = fit_affine_mapping(synthesize_observations(scene, 10, 1));
  EXPECT_EQ(m.rank, 7 * 5);
  ASSERT_EQ(m.undetermined.size(), 3u);
  bool found_plane = false;
  for (const auto& d : m.undetermined)
    if (d.description.find("cz") != std::string::npos &&
        d.description.find("1") != std::string::npos)
      found_plane = true;
  EXPECT_TRUE(found_plane);
}

TEST_F(Mapping, SuiteSparseQrAndDenseAgree) {
  const AffineMapping dense = fit_affine_mapping(fit, {1e-9, LeastSquaresMethod::kDenseCod});
  const AffineMapping automatic = fit_affine_mapping(fit);
  EXPECT_EQ(dense.rank, automatic.rank);
  EXPECT_LT((dense.t - automatic.t).norm(), 1e-8 * dense.t.norm());
#if VQG_WITH_SPQR
  EXPECT_EQ(automatic.method, LeastSquaresMethod::kSuiteSparseQR);
#endif
}

TEST_F(Mapping, PapersLinearFormCannotTranslate) {
  // Without the constant input it can only borrow cqx (0.87 .. 1 here) as a stand-in for one.
  const MappingResidual linear = rms(mapping_residuals(fit_linear_mapping(fit), held_out));
  EXPECT_GT(linear.position_m, 5.0 * position_noise_rms()) << linear.position_m;
}

TEST_F(Mapping, FilesRoundTrip) {
  const std::string affine_path =
      (vqgrasp::testing::process_scratch_folder() / "affine.yaml").string();
  const std::string rigid_path =
      (vqgrasp::testing::process_scratch_folder() / "rigid.yaml").string();
  const AffineMapping affine = fit_affine_mapping(fit);
  const RigidMapping rigid = fit_rigid_mapping(fit);
  save_mapping(affine, affine_path);
  save_mapping(rigid, rigid_path);
  const GraspMapping a = load_mapping(affine_path), r = load_mapping(rigid_path);
  EXPECT_STREQ(mapping_kind(a), "affine");
  EXPECT_STREQ(mapping_kind(r), "rigid");
  EXPECT_LT((std::get<AffineMapping>(a).t - affine.t).norm(), 1e-12);
  EXPECT_EQ(std::get<AffineMapping>(a).undetermined.size(), 2u);
  EXPECT_EQ(std::get<AffineMapping>(a).method, affine.method);
  for (const Observation& o : held_out) {
    EXPECT_LT((apply_mapping(a, o.camera) - affine.apply(o.camera)).norm(), 1e-12);
    EXPECT_LT((apply_mapping(r, o.camera) - rigid.apply(o.camera)).norm(), 1e-12);
  }
}

TEST_F(Mapping, ObservationCsvRoundTripAndErrors) {
  const std::string path =
      (vqgrasp::testing::process_scratch_folder() / "observations.csv").string();
  write_observations(fit, path);
  const auto back = read_observations(path);
  ASSERT_EQ(back.size(), fit.size());
  EXPECT_LT((back[3].robot - fit[3].robot).norm(), 1e-9);

  const std::string bad =
      (vqgrasp::testing::process_scratch_folder() / "bad_observations.csv").string();
  {
    std::ifstream in(path);
    std::ofstream out(bad);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (n == 4) line = "0.1,0.2,oops,1,0,0,0,0.1,0.2,0.3,1,0,0,0";
      out << line << "\r\n";
    }
  }
  try {
    read_observations(bad);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("cz"), std::string::npos) << e.what();
  }
  const std::string short_row =
      (vqgrasp::testing::process_scratch_folder() / "short_observations.csv").string();
  std::ofstream(short_row) << "cx,cy,cz,cqx,cqy,cqz,cqw,rx,ry,rz,rqx,rqy,rqz,rqw\n1,2,3\n";
  try {
    read_observations(short_row);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
  }
}

TEST_F(Mapping, MalformedMappingFileIsNamed) {
  const std::string path =
      (vqgrasp::testing::process_scratch_folder() / "bad_mapping.yaml").string();
  std::ofstream(path) << "%YAML:1.0\n---\nkind: affine\nrank: 3\n";
  try {
    load_mapping(path);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("T_m"), std::string::npos) << e.what();
  }
}

// A NaN rotation passed the rotation check (NaN > 1e-6 is false); a rank of 1e300 was cast to
// an integer (undefined behaviour).
TEST_F(Mapping, NonFiniteValuesAndBadRanksAreRefused) {
  const auto error = [](const std::string& text) {
    const std::string path =
        (vqgrasp::testing::process_scratch_folder() / "nonfinite_mapping.yaml").string();
    std::ofstream(path) << "%YAML:1.0\n---\n" << text;
    try {
      load_mapping(path);
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string matrix = "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [";
  const std::string translation =
      "translation: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [0, 0, 0]\n";
  EXPECT_EQ(error("kind: rigid\nrotation: " + matrix + "1, 0, 0, 0, 1, 0, 0, 0, 1]\n" +
                  translation + "yaw_offset: 0.5\n"),
            "");
  EXPECT_NE(error("kind: rigid\nrotation: " + matrix + "1, 0, 0, 0, .nan, 0, 0, 0, 1]\n" +
                  translation + "yaw_offset: 0.5\n")
                .find("'rotation' holds a NaN or infinite value"),
            std::string::npos);
  EXPECT_NE(error("kind: rigid\nrotation: " + matrix + "1, 0, 0, 0, 1, 0, 0, 0, 1]\n" +
                  translation + "yaw_offset: .inf\n")
                .find("'yaw_offset' is not a finite number"),
            std::string::npos);
  std::string t_m = "T_m: !!opencv-matrix\n   rows: 7\n   cols: 7\n   dt: d\n   data: [";
  for (int i = 0; i < 49; ++i) t_m += (i ? ", " : "") + std::to_string(i % 8 == 0 ? 1 : 0);
  t_m += "]\n";
  EXPECT_EQ(error("kind: affine\n" + t_m + "rank: 7\n"), "");
  EXPECT_NE(error("kind: affine\n" + t_m + "rank: 1e300\n").find("'rank' must be an integer"),
            std::string::npos);
}

// OpenCV 4.6's YAML reader aborts the process on an empty key after blanks (fuzz_mapping's
// finding), so such a file must be refused, naming its line, before OpenCV reads it.
TEST_F(Mapping, EmptyKeysAreRefusedBeforeOpenCvReadsThem) {
  const std::string path =
      (vqgrasp::testing::process_scratch_folder() / "empty_key_mapping.yaml").string();
  const auto line_of_error = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      load_mapping(path);
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("an empty key"), std::string::npos) << e.what();
      return e.line();
    }
    return 0L;
  };
  EXPECT_EQ(line_of_error("%YAML:1.0\n d: d\n :"), 3);
  EXPECT_EQ(line_of_error("%YAML:1.0\nkind: rigid\nm: { a: 1, : 2 }\n"), 3);
  EXPECT_EQ(line_of_error("%YAML:1.0\na:\n   b: 1\n   : 2\n"), 4);
}

// OpenCV 4.6's YAML reader loops forever on a bare scalar line in block context (fuzz_camera's
// finding); that and a NUL byte are refused, naming the line, before OpenCV reads the file.
TEST_F(Mapping, LinesOpenCvWouldLoopOnAreRefusedBeforeItReadsThem) {
  const std::string path =
      (vqgrasp::testing::process_scratch_folder() / "bare_line_mapping.yaml").string();
  const auto error = [&](const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
    try {
      load_mapping(path);
    } catch (const FileError& e) {
      return std::to_string(e.line()) + " " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_NE(error("%YAML:1.0\n n: d\npe\n- n").find("3 "), std::string::npos);
  EXPECT_NE(error("%YAML:1.0\n n: d\npe\n- n").find("neither \"key: value\" nor \"- item\""),
            std::string::npos);
  EXPECT_NE(error(std::string("%YAML:1.0\nkind: rigid\n  x") + '\0' + "y: 1\n").find("3 "),
            std::string::npos);
  EXPECT_NE(error(std::string("%YAML:1.0\nkind: rigid\n  x") + '\0' + "y: 1\n").find("NUL byte"),
            std::string::npos);
  // What OpenCV writes passes: flow sequences over several lines, block sequences, comments.
  const std::string written = error(
      "%YAML:1.0\n---\n# a comment\nkind: affine\ninputs:\n   - cx\n   - \"1\"\n"
      "weights: [ 0., 1.,\n       2. ]\nundetermined:\n   -\n      description: cqz\n");
  EXPECT_EQ(written.find("neither \"key"), std::string::npos) << written;
  EXPECT_EQ(written.find("NUL"), std::string::npos) << written;
  // Colons elsewhere are no keys: the file is read (and refused later for what it lacks).
  std::ofstream(path) << "%YAML:1.0\nkind: rigid\nnote: \"a: b\"\n";
  EXPECT_THROW(load_mapping(path), FileError);
  try {
    load_mapping(path);
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()).find("an empty key"), std::string::npos) << e.what();
  }
}

// Other inputs OpenCV 4.6's reader loops on (fuzz_camera, fuzz_mapping) are found by reading the
// file in a helper process first (test_opencv_probe.cpp): refused, and this process goes on.
TEST_F(Mapping, FilesOpenCvHangsOnAreRefusedAndTheProcessGoesOn) {
  const std::string path =
      (vqgrasp::testing::process_scratch_folder() / "hanging_mapping.yaml").string();
  std::ofstream(path, std::ios::binary) << "%YAML:1.: {et7:05\x10 :%YAM{{\n   rows:@6\n"
                                           "{0e-0{{{{{{{{({{{{{{\n   rows:@6\n{0e-0101";
  try {
    load_mapping(path);
    ADD_FAILURE() << "read";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("does not finish reading it"), std::string::npos)
        << e.what();
  }
}

TEST_F(Mapping, RigidNeedsThreeSpreadObservations) {
  EXPECT_THROW(fit_rigid_mapping({fit[0], fit[1]}), ValueError);
  std::vector<Observation> one_place{fit[0], fit[1], fit[2]};
  for (Observation& o : one_place) o.camera.head<3>() = fit[0].camera.head<3>();
  EXPECT_THROW(fit_rigid_mapping(one_place), ValueError);
}

}  // namespace
}  // namespace vqgrasp::kinematics
