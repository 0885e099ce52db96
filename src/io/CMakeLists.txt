target_sources(vqgrasp PRIVATE safetensors.cpp)
