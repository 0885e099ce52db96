vqg_add_test(test_models SOURCES test_models.cpp test_pytorch_models.cpp test_checkpoint.cpp
                         test_torch_import.cpp
             LIBS vqgrasp::vqgrasp)

# The tool's model summary (training itself is tested in tests/train).
add_test(NAME tools.train_rggcnn2_describe_ggcnn
         COMMAND train_rggcnn2 --describe ggcnn)
set_tests_properties(tools.train_rggcnn2_describe_ggcnn PROPERTIES
                     PASS_REGULAR_EXPRESSION "\ntotal parameters: 67604\n$")
add_test(NAME tools.train_rggcnn2_describe_ggcnn2_json
         COMMAND train_rggcnn2 --describe ggcnn2 --json)
set_tests_properties(tools.train_rggcnn2_describe_ggcnn2_json PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"total_parameters\":70548}")
# The PyTorch converter, end to end (skipped when /usr/bin/python3 has no torch).
if(EXISTS /usr/bin/python3)
  add_test(NAME tools.convert_pytorch_checkpoint
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_converter.py
                   ${PROJECT_SOURCE_DIR}/tools/convert_pytorch_checkpoint.py
                   $<TARGET_FILE:test_models> ${CMAKE_CURRENT_BINARY_DIR}/converter)
  set_tests_properties(tools.convert_pytorch_checkpoint PROPERTIES SKIP_RETURN_CODE 77)
else()
  message(STATUS "No /usr/bin/python3: the PyTorch converter test is not added")
endif()
