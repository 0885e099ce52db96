<?xml version="1.0"?>
<!-- vqgrasp's ROS 1 node as a package, so that rospack, roslaunch and rossrv find it once its
     share folder is on ROS_PACKAGE_PATH (docs/ros.md). -->
<package format="2">
  <name>vqgrasp_ros</name>
  <version>0.1.0</version>
  <description>Grasp detection (GG-CNN, GG-CNN2, GR-ConvNet3, RGGCNN, RGGCNN2) on camera frames,
    grasp poses in the robot's base frame and Baxter joint trajectories.</description>
  <maintainer email="developers@vqgrasp.invalid">the vqgrasp developers</maintainer>
  <license>BSD</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>rosbag</depend>
  <depend>tf2_ros</depend>
</package>
