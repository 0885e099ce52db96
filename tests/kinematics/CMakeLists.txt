# Tests of vqgrasp::kinematics, and of its two tools run as programs.
vqg_add_test(test_kinematics
  SOURCES urdf_chain.cpp test_baxter_model.cpp
  LIBS vqgrasp::kinematics)
