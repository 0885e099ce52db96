target_sources(vqgrasp PRIVATE budget_curve.cpp losses.cpp lr_schedule.cpp options_json.cpp ratio_sweep.cpp report.cpp
                               run_folder.cpp sweep_comparison.cpp sweep_report.cpp
                               two_phase.cpp gradient_sum.cpp)
