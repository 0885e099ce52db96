# Sources of the robot area (in vqgrasp): the detector's grasp through the kinematics to joint
# waypoints, and the simulated check of that chain.
target_sources(vqgrasp PRIVATE
  chain_check.cpp
  grasp_depth.cpp
  ground_truth_detection.cpp
  plan_grasp.cpp
  plan_report.cpp
  tabletop_scene.cpp)
