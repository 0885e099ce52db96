vqg_add_test(test_grasp SOURCES test_rectangle.cpp test_target_maps.cpp test_overlay.cpp LIBS vqgrasp::vqgrasp)
vqg_add_test(test_grasp_detection SOURCES test_iou.cpp test_metric.cpp test_post_process.cpp test_detect.cpp
             LIBS vqgrasp::vqgrasp)
