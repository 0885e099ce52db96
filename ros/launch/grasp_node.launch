<!-- vqgrasp's grasp node beside a RealSense driver (realsense2_camera's rs_camera.launch with
     align_depth:=true publishes these topics). docs/ros.md lists every parameter.
     roslaunch vqgrasp_ros grasp_node.launch checkpoint:=/path/best.safetensors mapping:=/path/mapping.yaml -->
<launch>
  <arg name="checkpoint"/>
  <arg name="mapping" default=""/>
  <arg name="use_tf" default="false"/>
  <arg name="arm" default="left"/>
  <arg name="camera_ns" default="/camera"/>
  <node pkg="vqgrasp_ros" type="grasp_node" name="grasp_node" output="screen">
    <param name="checkpoint" value="$(arg checkpoint)"/>
    <param name="mapping" value="$(arg mapping)"/>
    <param name="use_tf" value="$(arg use_tf)"/>
    <param name="arm" value="$(arg arm)"/>
    <param name="base_frame" value="base"/>
    <param name="min_quality" value="0.2"/>
    <remap from="image" to="$(arg camera_ns)/color/image_raw"/>
    <remap from="depth" to="$(arg camera_ns)/aligned_depth_to_color/image_raw"/>
    <remap from="camera_info" to="$(arg camera_ns)/color/camera_info"/>
  </node>
</launch>
