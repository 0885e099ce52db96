vqg_add_test(test_io SOURCES test_safetensors.cpp test_line_chart.cpp test_torch_checkpoint.cpp LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json)
