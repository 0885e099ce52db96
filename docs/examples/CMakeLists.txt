# The documentation's example programs, built with the tests so they keep compiling.
add_executable(example_detect_grasps detect_grasps.cpp)
target_link_libraries(example_detect_grasps PRIVATE vqgrasp::vqgrasp opencv_imgcodecs)
set_target_properties(example_detect_grasps PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                       "${PROJECT_BINARY_DIR}/examples")

add_executable(example_plan_grasp plan_grasp.cpp)
target_link_libraries(example_plan_grasp PRIVATE vqgrasp::vqgrasp opencv_imgcodecs)
set_target_properties(example_plan_grasp PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                    "${PROJECT_BINARY_DIR}/examples")
