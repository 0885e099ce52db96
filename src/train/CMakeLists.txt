target_sources(vqgrasp PRIVATE losses.cpp lr_schedule.cpp options_json.cpp report.cpp run_folder.cpp
                               two_phase.cpp)
