# Tests of vqgrasp::kinematics, and of its two tools run as programs.
vqg_add_test(test_kinematics
  SOURCES urdf_chain.cpp test_baxter_model.cpp test_ik.cpp test_orientation.cpp test_camera.cpp test_least_squares.cpp test_mapping.cpp test_trajectory.cpp
  LIBS vqgrasp::kinematics)
