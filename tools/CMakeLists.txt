# Command-line tools: one small main() each over the library; binaries land in build/bin.
add_library(vqgrasp_tool_common STATIC common/tool_app.cpp)
target_link_libraries(vqgrasp_tool_common PUBLIC vqgrasp_support CLI11::CLI11)
target_include_directories(vqgrasp_tool_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/common")
vqg_configure_executable(vqgrasp_tool_common)
# The dataset options every tool that reads a dataset folder shares.
add_library(vqgrasp_tool_dataset STATIC common/dataset_cli.cpp)
target_link_libraries(vqgrasp_tool_dataset PUBLIC vqgrasp_tool_common vqgrasp::vqgrasp)
vqg_configure_executable(vqgrasp_tool_dataset)
# The training options train_rggcnn2 and sweep_ratios share.
add_library(vqgrasp_training_flags STATIC common/training_flags.cpp)
target_link_libraries(vqgrasp_training_flags PUBLIC vqgrasp_tool_dataset vqgrasp::vqgrasp)
vqg_configure_executable(vqgrasp_training_flags)

# vqg_add_tool(NAME LIBS lib...): tools/NAME.cpp linked with the tool helpers and LIBS.
function(vqg_add_tool name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vqgrasp_tool_common ${ARG_LIBS})
  vqg_configure_executable(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

vqg_add_tool(vqgrasp_build_info LIBS vqgrasp::support)
vqg_add_tool(train_rggcnn2 LIBS vqgrasp_training_flags nlohmann_json::nlohmann_json)
vqg_add_tool(sweep_ratios LIBS vqgrasp_training_flags)
vqg_add_tool(compare_sweeps LIBS vqgrasp::vqgrasp)
vqg_add_tool(import_checkpoint LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
vqg_add_tool(export_onnx LIBS vqgrasp::vqgrasp)
vqg_add_tool(cornell_info LIBS vqgrasp_tool_dataset)
vqg_add_tool(make_synthetic_cornell LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
vqg_add_tool(baxter_kinematics LIBS vqgrasp::kinematics)
vqg_add_tool(calibrate_mapping LIBS vqgrasp::kinematics)

# The detection options, image files and overlay predict_grasp and plan_grasp share (and the
# checkpoint naming evaluate_iou shares with them).
add_library(vqgrasp_tool_detection STATIC common/detection_cli.cpp)
target_link_libraries(vqgrasp_tool_detection PUBLIC vqgrasp_tool_common vqgrasp::vqgrasp
                                             PRIVATE opencv_imgcodecs)
vqg_configure_executable(vqgrasp_tool_detection)

vqg_add_tool(predict_grasp LIBS vqgrasp_tool_detection nlohmann_json::nlohmann_json)
vqg_add_tool(evaluate_iou LIBS vqgrasp_tool_dataset vqgrasp_tool_detection)
vqg_add_tool(plan_grasp LIBS vqgrasp_tool_detection)
vqg_add_tool(simulate_grasp_chain LIBS vqgrasp::vqgrasp)

# The labelling tool (docs/labelling.md), its page embedded from tools/label_page.
if(TARGET vqgrasp_labelling)
  set(vqg_page_files "${CMAKE_CURRENT_SOURCE_DIR}/label_page/index.html"
                     "${CMAKE_CURRENT_SOURCE_DIR}/label_page/label.js"
                     "${CMAKE_CURRENT_SOURCE_DIR}/label_page/label.css")
  add_custom_command(
    OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/label_page.cpp"
    COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/label_page.cpp"
            "-DFILES=${vqg_page_files}" -P "${CMAKE_CURRENT_SOURCE_DIR}/label_page/embed_page.cmake"
    DEPENDS ${vqg_page_files} "${CMAKE_CURRENT_SOURCE_DIR}/label_page/embed_page.cmake"
    COMMENT "Embedding the labelling page" VERBATIM)
  vqg_add_tool(vqgrasp_label LIBS vqgrasp_labelling)
  target_sources(vqgrasp_label PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/label_page.cpp")
  target_include_directories(vqgrasp_label PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/label_page")
endif()
