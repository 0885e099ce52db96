vqg_add_test(test_data SOURCES test_rectangle_file.cpp test_cornell.cpp test_jacquard.cpp test_jacquard_loader.cpp test_crop.cpp test_inputs.cpp test_splits.cpp test_split_spec.cpp
             test_synthetic.cpp test_loader.cpp test_summary.cpp
             LIBS vqgrasp::vqgrasp opencv_imgcodecs nlohmann_json::nlohmann_json)
if(TARGET cornell_info AND TARGET make_synthetic_cornell)
  vqg_add_test(test_data_tools SOURCES test_tools.cpp
               LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
  add_dependencies(test_data_tools cornell_info make_synthetic_cornell)
endif()
