# Tests of vqgrasp::kinematics, and of its two tools run as programs.
vqg_add_test(test_kinematics
  SOURCES urdf_chain.cpp test_baxter_model.cpp test_ik.cpp test_orientation.cpp test_camera.cpp test_least_squares.cpp test_mapping.cpp test_opencv_probe.cpp test_trajectory.cpp
          test_reports.cpp
  LIBS vqgrasp::kinematics nlohmann_json::nlohmann_json)

if(TARGET baxter_kinematics AND TARGET calibrate_mapping)
  vqg_add_test(test_kinematics_tools
    SOURCES test_tools.cpp
    LIBS vqgrasp::kinematics nlohmann_json::nlohmann_json)
  target_compile_definitions(test_kinematics_tools PRIVATE
    BAXTER_KINEMATICS_EXE="$<TARGET_FILE:baxter_kinematics>"
    CALIBRATE_MAPPING_EXE="$<TARGET_FILE:calibrate_mapping>")
  add_dependencies(test_kinematics_tools baxter_kinematics calibrate_mapping)
endif()
