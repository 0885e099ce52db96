vqg_add_test(test_grasp SOURCES test_rectangle.cpp test_target_maps.cpp LIBS vqgrasp::vqgrasp)
vqg_add_test(test_grasp_detection SOURCES test_iou.cpp test_metric.cpp test_post_process.cpp test_detect.cpp LIBS vqgrasp::vqgrasp)
vqg_add_test(test_evaluate_iou SOURCES test_evaluate_iou.cpp
             LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
if(TARGET evaluate_iou)
  add_dependencies(test_evaluate_iou evaluate_iou)
endif()
