target_sources(vqgrasp PRIVATE placeholder.cpp)
