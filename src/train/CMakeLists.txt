target_sources(vqgrasp PRIVATE losses.cpp two_phase.cpp)
