vqg_add_test(test_train SOURCES test_losses.cpp test_two_phase.cpp test_report.cpp
             test_lr_schedule.cpp test_resume.cpp
             LIBS vqgrasp::vqgrasp opencv_imgcodecs nlohmann_json::nlohmann_json)

# Faults: train_rggcnn2 killed at random moments, a full disk, one thread against two. They run
# the tools, so the tools must be built first.
vqg_add_test(test_train_faults SOURCES test_kill_resume.cpp test_disk_full.cpp
             test_thread_counts.cpp
             LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
add_dependencies(test_train_faults train_rggcnn2 make_synthetic_cornell evaluate_iou)

# train_rggcnn2 as a user runs it: a tiny synthetic set, one epoch per phase, then the files.
add_test(NAME tools.train_rggcnn2_end_to_end
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:train_rggcnn2>
                 -DMAKE_DATA=$<TARGET_FILE:make_synthetic_cornell>
                 -DEVALUATE=$<TARGET_FILE:evaluate_iou>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/train_tool
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_train_tool.cmake)
set_tests_properties(tools.train_rggcnn2_end_to_end PROPERTIES TIMEOUT 600)

# sweep_ratios: a 2-model x 2-ratio x 1-seed sweep on tiny synthetic data, then its resumption.
add_test(NAME tools.sweep_ratios_tiny
         COMMAND ${CMAKE_COMMAND} -DSWEEP=$<TARGET_FILE:sweep_ratios>
                 -DMAKE_DATA=$<TARGET_FILE:make_synthetic_cornell>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sweep_tool
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_sweep_tool.cmake)
set_tests_properties(tools.sweep_ratios_tiny PROPERTIES TIMEOUT 300)
