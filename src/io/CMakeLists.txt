target_sources(vqgrasp PRIVATE line_chart.cpp onnx_file.cpp png_file.cpp safetensors.cpp torch_checkpoint.cpp
                               torch_pickle.cpp)
