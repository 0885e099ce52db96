target_sources(vqgrasp PRIVATE losses.cpp report.cpp two_phase.cpp)
