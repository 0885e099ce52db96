# Tests of robot: grasp depth, plan_grasp and its statuses, the simulated tabletop and the
# simulated check of the chain; and plan_grasp / simulate_grasp_chain run as programs.
vqg_add_test(test_robot
  SOURCES test_grasp_depth.cpp test_plan_grasp.cpp test_tabletop_scene.cpp test_chain_check.cpp
  LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)

if(TARGET plan_grasp AND TARGET predict_grasp AND TARGET simulate_grasp_chain)
  vqg_add_test(test_robot_tools SOURCES test_robot_tools.cpp
               LIBS vqgrasp::vqgrasp opencv_imgcodecs nlohmann_json::nlohmann_json)
  foreach(dependency IN ITEMS plan_grasp predict_grasp simulate_grasp_chain calibrate_mapping
                              train_rggcnn2 make_synthetic_cornell example_plan_grasp)
    if(TARGET ${dependency})
      add_dependencies(test_robot_tools ${dependency})
    endif()
  endforeach()
endif()
