// make_cornell_bag: a rosbag of real Cornell frames as a RealSense driver would publish them - the
// colour image (bgr8), the depth image registered to it (16UC1 millimetres as the driver's, or
// 32FC1 metres; from pcdXXXXd.tiff, holes 0) and the colour camera's camera_info, each frame's
// three messages with one stamp (camera_info recorded first), frames 0.1 s apart. The node's test
// replays the bag this made (ros/test/fixtures/cornell_frames.bag; docs/ros.md).
#include <rosbag/bag.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tool_app.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/kinematics/camera.hpp"
#include "vqgrasp/rosnode/message_conversions.hpp"
#include "vqgrasp/support/error.hpp"

using namespace vqgrasp;

int main(int argc, char** argv) {
  CLI::App app{"Write real Cornell frames (colour, depth, camera_info) into a rosbag",
               "make_cornell_bag"};
  std::vector<std::string> images;
  std::string out, camera, frame_id = "camera_color_optical_frame";
  app.add_option("images", images, "pcdXXXXr.png files; each one's pcdXXXXd.tiff is its depth")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "the bag to write")->required();
  app.add_option("--camera", camera, "camera YAML (default: the shipped D435 at 640x480)");
  app.add_option("--frame-id", frame_id, "the camera's optical frame");
  bool metres = false;
  app.add_flag("--float-depth", metres, "depth as 32FC1 metres (default: 16UC1 millimetres)");
  return tools::run_tool(app, argc, argv, [&] {
    ros::Time::init();
    const kinematics::CameraModel model =
        kinematics::load_camera(camera.empty() ? kinematics::default_camera_file() : camera);
    rosbag::Bag bag;
    try {
      bag.open(out, rosbag::bagmode::Write);
      bag.setCompression(rosbag::compression::BZ2);
    } catch (const rosbag::BagException& e) {
      throw FileError(out, e.what());
    }
    for (std::size_t i = 0; i < images.size(); ++i) {
      const cv::Mat bgr = cv::imread(images[i], cv::IMREAD_COLOR);
      if (bgr.empty()) throw FileError(images[i], "not a readable image");
      std::string depth_file = images[i];
      const std::size_t r = depth_file.rfind("r.png");
      if (r == std::string::npos || r + 5 != depth_file.size())
        throw FileError(images[i], "not a Cornell colour image (pcdXXXXr.png)");
      depth_file.replace(r, 5, "d.tiff");
      cv::Mat depth = data::read_depth_tiff(depth_file);
      cv::patchNaNs(depth, 0.0);
      if (!metres) depth.convertTo(depth, CV_16UC1, 1000.0);  // rounded; beyond 65.5 m saturates
      std_msgs::Header header;
      header.seq = static_cast<std::uint32_t>(i);
      header.stamp = ros::Time(1.0 + 0.1 * static_cast<double>(i));
      header.frame_id = frame_id;
      // The camera_info is recorded a millisecond ahead, so that a replay has it before the
      // frame's images (a bag orders messages of one time stamp in no particular way).
      bag.write("/camera/color/camera_info", header.stamp - ros::Duration(0.001),
                rosnode::camera_info_message(model, header));
      bag.write("/camera/color/image_raw", header.stamp, rosnode::image_message(bgr, header));
      bag.write("/camera/aligned_depth_to_color/image_raw", header.stamp,
                rosnode::image_message(depth, header));
    }
    bag.close();
    std::cerr << "make_cornell_bag: " << images.size() << " frames in " << out << "\n";
    return 0;
  });
}
