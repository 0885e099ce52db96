target_sources(vqgrasp PRIVATE line_chart.cpp safetensors.cpp)
