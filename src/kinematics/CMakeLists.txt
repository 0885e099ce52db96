# Sources of vqgrasp::kinematics (camera, orientation, mappings, Baxter FK/IK, trajectory).
target_sources(vqgrasp_kinematics PRIVATE
  affine_mapping.cpp
  arm_report.cpp
  baxter_model.cpp
  camera.cpp
  csv_table.cpp
  file_storage.cpp
  grasp_target.cpp
  gripper.cpp
  ik.cpp
  least_squares.cpp
  mapping_file.cpp
  mapping_fit.cpp
  observations.cpp
  opencv_probe.cpp
  orientation.cpp
  plan_error.cpp
  pose.cpp
  public_layout.cpp
  rigid_mapping.cpp
  synthetic_observations.cpp
  trajectory.cpp)
