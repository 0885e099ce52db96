# Tests of detect: the detector on PyTorch weights, and evaluate_iou / predict_grasp run as programs.
vqg_add_test(test_detector SOURCES test_detector.cpp test_detection_window.cpp
             test_checkpoint_conversion.cpp test_uncertainty.cpp
             LIBS vqgrasp::vqgrasp opencv_imgcodecs)
vqg_add_test(test_evaluate_iou SOURCES test_evaluate_iou.cpp
             LIBS vqgrasp::vqgrasp opencv_imgcodecs nlohmann_json::nlohmann_json)
if(TARGET evaluate_iou)
  add_dependencies(test_evaluate_iou evaluate_iou)
endif()
add_subdirectory("${PROJECT_SOURCE_DIR}/docs/examples" "${PROJECT_BINARY_DIR}/docs/examples")
vqg_add_test(test_predict_grasp SOURCES test_predict_grasp.cpp
             LIBS vqgrasp::vqgrasp opencv_imgcodecs nlohmann_json::nlohmann_json)
foreach(dependency IN ITEMS evaluate_iou predict_grasp example_detect_grasps)
  if(TARGET ${dependency})
    add_dependencies(test_predict_grasp ${dependency})
  endif()
endforeach()
vqg_add_test(test_jacquard_tools SOURCES test_jacquard_tools.cpp
             LIBS nlohmann_json::nlohmann_json)
foreach(dependency IN ITEMS cornell_info train_rggcnn2 evaluate_iou predict_grasp)
  if(TARGET ${dependency})
    add_dependencies(test_jacquard_tools ${dependency})
  endif()
endforeach()
# Parity with the authors' code on the released networks (fixtures from benchmarks/peer/): 300
# detections, 30 s here and five minutes under ASan, so they start early.
vqg_add_test(test_authors_parity SOURCES test_authors_parity.cpp
             LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json
             COST 500)
