# The training flags train_rggcnn2 and sweep_ratios share.
if(TARGET vqgrasp_training_flags)
  vqg_add_test(test_training_flags SOURCES test_training_flags.cpp LIBS vqgrasp_training_flags)
endif()

# The command-line tools as a whole: every tool against bad input (docs/reliability.md's table).
set(vqg_tools make_synthetic_cornell train_rggcnn2 evaluate_iou predict_grasp sweep_ratios
    compare_sweeps cornell_info calibrate_mapping plan_grasp baxter_kinematics
    simulate_grasp_chain import_checkpoint export_onnx)
foreach(tool IN LISTS vqg_tools)
  if(NOT TARGET ${tool})
    return()
  endif()
endforeach()
vqg_add_test(test_bad_input SOURCES test_bad_input.cpp LIBS opencv_imgcodecs)
target_compile_definitions(test_bad_input PRIVATE VQG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_bad_input ${vqg_tools})
