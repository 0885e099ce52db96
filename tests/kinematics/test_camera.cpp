// Camera files (the shipped D435 file, a written one, malformed ones) and pixel <-> camera XYZ
// with distortion and crop offsets.
#include <gtest/gtest.h>

#include <fstream>

#include "support/scratch_folder.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = (vqgrasp::testing::process_scratch_folder() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(Camera, LoadsTheShippedD435File) {
  const CameraModel c = load_camera(default_camera_file());
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_GT(c.fx, 500.0);
  EXPECT_EQ(c.distortion.size(), 5u);
}

TEST(Camera, SaveLoadRoundTrip) {
  CameraModel c{600.5, 601.5, 321.0, 239.0, {0.1, -0.05, 0.001, -0.002, 0.01}, 640, 480};
  const std::string path = (vqgrasp::testing::process_scratch_folder() / "camera.yaml").string();
  save_camera(c, path);
  const CameraModel back = load_camera(path);
  EXPECT_DOUBLE_EQ(back.fx, c.fx);
  EXPECT_DOUBLE_EQ(back.cy, c.cy);
  EXPECT_EQ(back.distortion, c.distortion);
}

TEST(Camera, WithoutDistortionRoundTrip) {
  const CameraModel c{500.0, 500.0, 320.0, 240.0, {}, 640, 480};
  const std::string path =
      (vqgrasp::testing::process_scratch_folder() / "camera_no_distortion.yaml").string();
  save_camera(c, path);
  EXPECT_TRUE(load_camera(path).distortion.empty());
}

TEST(Camera, PrincipalPointLiesOnTheAxis) {
  const CameraModel c = load_camera(default_camera_file());
  const Eigen::Vector3d p = pixel_to_camera(c, c.cx, c.cy, 0.7);
  EXPECT_LT((p - Eigen::Vector3d(0, 0, 0.7)).norm(), 1e-12);
  // One focal length to the right at depth d is d to the right (x right, y down, z forward).
  EXPECT_NEAR(pixel_to_camera(c, c.cx + c.fx, c.cy, 0.5).x(), 0.5, 1e-12);
  EXPECT_NEAR(pixel_to_camera(c, c.cx, c.cy + c.fy, 0.5).y(), 0.5, 1e-12);
}

TEST(Camera, DistortedRoundTrip) {
  const CameraModel c{615.0, 612.0, 318.0, 243.0, {0.12, -0.25, 0.001, -0.0015, 0.1}, 640, 480};
  for (double u : {0.0, 170.0, 245.0, 320.0, 639.0})
    for (double v : {0.0, 90.0, 210.0, 479.0}) {
      const Eigen::Vector3d p = pixel_to_camera(c, u, v, 0.8);
      EXPECT_NEAR(p.z(), 0.8, 1e-12);
      const Eigen::Vector2d back = camera_to_pixel(c, p);
      EXPECT_NEAR(back.x(), u, 1e-6);
      EXPECT_NEAR(back.y(), v, 1e-6);
    }
  // With distortion the back-projection differs from the ideal pinhole one.
  const Eigen::Vector3d corner = pixel_to_camera(c, 0.0, 0.0, 1.0);
  EXPECT_GT(std::abs(corner.x() - (0.0 - c.cx) / c.fx), 1e-3);
}

TEST(Camera, RejectsBadDepth) {
  const CameraModel c = load_camera(default_camera_file());
  EXPECT_THROW(pixel_to_camera(c, 1, 1, 0.0), ValueError);
  EXPECT_THROW(pixel_to_camera(c, 1, 1, std::nan("")), ValueError);
  EXPECT_THROW(camera_to_pixel(c, Eigen::Vector3d(0, 0, -1)), ValueError);
}

TEST(Camera, MalformedYamlNamesFileAndLine) {
  const std::string path = write_text("bad_camera.yaml",
                                      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                                      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                                      "   dt: d\n   data: [ 1, 2, [3 ]\nfoo: : :\n");
  try {
    load_camera(path);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad_camera.yaml:"), std::string::npos) << e.what();
  }
}

TEST(Camera, MissingKeyIsNamed) {
  const std::string path =
      write_text("no_matrix.yaml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n");
  try {
    load_camera(path);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      load_camera((vqgrasp::testing::process_scratch_folder() / "does_not_exist.yaml").string()),
      FileError);
  // Found by fuzz_camera: a top level, a second document or a matrix that is not a map made a
  // key lookup an OpenCV assertion.
  for (const char* text :
       {"%YAML:1.0\n---\n- 1\n- 2\n", "%YAML:1.0%Y\n--AML-:",
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: 3\n",
        "%YAML:1.0\n---\nimage_width: 640\n---\n- 1\n- 2\n"}) {
    try {
      load_camera(write_text("not_a_map.yaml", text));
      ADD_FAILURE() << "read: " << text;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("not_a_map.yaml"), std::string::npos) << e.what();
    }
  }
}

// A size cast to int from 1e300 or NaN was undefined behaviour; a NaN focal centre or a
// three-channel matrix were taken as they were.
TEST(Camera, SizesAreWholeNumbersAndValuesFinite) {
  const auto error = [](const std::string& name, const std::string& width,
                        const std::string& matrix, const std::string& channels) {
    const std::string path = write_text(
        name, "%YAML:1.0\n---\nimage_width: " + width +
                  "\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                  "   dt: " +
                  channels + "\n   data: [" + matrix + "]\n");
    try {
      load_camera(path);
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string k = "600, 0, 320, 0, 600, 240, 0, 0, 1";
  EXPECT_EQ(error("good.yaml", "640", k, "d"), "");
  for (const char* width : {"1e300", ".nan", "640.5", "0", "-3"})
    EXPECT_NE(error("width.yaml", width, k, "d").find("key 'image_width' "), std::string::npos)
        << width << ": " << error("width.yaml", width, k, "d");
  EXPECT_NE(
      error("nan.yaml", "640", "600, 0, .nan, 0, 600, 240, 0, 0, 1", "d").find("NaN or infinite"),
      std::string::npos);
  // Found by fuzz_camera: a matrix declaring more values than it holds made OpenCV allocate what
  // the header said (a 200-byte file asked for 80 GB) before reading the data.
  const std::string huge = write_text(
      "huge.yaml",
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n"
      "   rows: 3\n   cols: 3\n   dt: d\n   data: [" +
          k +
          "]\n"
          "distortion_coefficients: !!opencv-matrix\n   rows: 2000000000\n   cols: 5\n   dt: d\n"
          "   data: [ 0., 0., 0., 0., 0. ]\n");
  try {
    load_camera(huge);
    ADD_FAILURE() << "a matrix larger than its data was read";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 2000000000x5 values but holds 5"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NE(error("channels.yaml", "640", k + ", " + k + ", " + k, "\"3d\"").find("3 channels"),
            std::string::npos)
      << error("channels.yaml", "640", k + ", " + k + ", " + k, "\"3d\"");
}

}  // namespace
}  // namespace vqgrasp::kinematics
