target_sources(vqgrasp PRIVATE line_chart.cpp png_file.cpp safetensors.cpp)
