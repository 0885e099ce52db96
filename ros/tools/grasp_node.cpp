// grasp_node: vqgrasp's ROS 1 node (vqgrasp/rosnode/grasp_node.hpp; docs/ros.md lists its topics,
// service and parameters). Live, it spins until shut down; with ~bag it runs on the bag's frames,
// reports how many it planned and exits. A setting or file it cannot use is one fatal log line
// and exit status 1.
#include <cstring>
#include <iostream>

#include "vqgrasp/rosnode/grasp_node.hpp"
#include "vqgrasp/support/build_info.hpp"
#include "vqgrasp/support/error.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::cout << "usage: rosrun vqgrasp_ros grasp_node _checkpoint:=FILE _mapping:=FILE "
                   "[image:=TOPIC depth:=TOPIC camera_info:=TOPIC] [_name:=value ...]\n"
                   "Detects grasps on camera frames and plans Baxter's grasp; the topics, the "
                   "~plan_grasp service and every parameter are in docs/ros.md.\n";
      return 0;
    }
    if (!std::strcmp(argv[i], "--version")) {
      std::cout << "grasp_node " << vqgrasp::build_info().version << "\n";
      return 0;
    }
  }
  ros::init(argc, argv, "grasp_node");
  ros::NodeHandle node, private_node("~");
  try {
    vqgrasp::rosnode::NodeSettings settings = vqgrasp::rosnode::read_settings(private_node);
    const bool offline = !settings.bag.empty();
    vqgrasp::rosnode::GraspNode grasp_node(node, private_node, std::move(settings));
    if (offline) {
      grasp_node.play_bag();
      const auto& c = grasp_node.counts();
      ROS_INFO_STREAM("bag done: " << c.frames << " frames processed, " << c.planned << " planned, "
                                   << c.refused << " refused");
      return 0;
    }
    ROS_INFO_STREAM("ready: grasps on " << node.resolveName("image") << ", service "
                                        << private_node.resolveName("plan_grasp"));
    ros::spin();
  } catch (const vqgrasp::Error& e) {
    ROS_FATAL_STREAM(e.what());
    return 1;
  }
  return 0;
}
