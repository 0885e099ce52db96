vqg_add_test(test_support SOURCES test_progress.cpp test_build_info.cpp test_data_paths.cpp
             test_atomic_file.cpp test_communicator.cpp
             LIBS vqgrasp::support)
# The single-process communicator alone, also in a build whose library talks MPI.
vqg_add_test(test_communicator_serial SOURCES test_communicator.cpp
             ${PROJECT_SOURCE_DIR}/src/support/communicator_serial.cpp)
target_include_directories(test_communicator_serial PRIVATE "${PROJECT_SOURCE_DIR}/include")
