vqg_add_test(test_support SOURCES test_progress.cpp test_build_info.cpp test_data_paths.cpp
             test_atomic_file.cpp
             LIBS vqgrasp::support)
