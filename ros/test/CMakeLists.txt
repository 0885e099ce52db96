# The node's tests: message conversions without a ROS master; the node as a process against a
# roscore the test starts on a free port, on live topics and on the shipped bag of real frames.
find_package(GTest REQUIRED)  # imported targets are seen only where they are found
set(VQG_FIXTURE_DIR "${PROJECT_SOURCE_DIR}/tests/fixtures")
vqg_add_test(test_message_conversions SOURCES test_message_conversions.cpp LIBS vqgrasp_rosnode)
vqg_add_test(test_grasp_node SOURCES test_grasp_node.cpp
             LIBS vqgrasp_rosnode nlohmann_json::nlohmann_json opencv_imgcodecs)
target_include_directories(test_grasp_node PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../testing")
add_dependencies(test_grasp_node grasp_node plan_grasp calibrate_mapping import_checkpoint)
target_compile_definitions(test_grasp_node PRIVATE
  VQG_ROS_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  VQG_ROS_PYTHON_DIR="${vqg_ros_python}")
