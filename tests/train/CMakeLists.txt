vqg_add_test(test_train SOURCES test_losses.cpp test_two_phase.cpp test_report.cpp
             test_lr_schedule.cpp test_resume.cpp test_ratio_sweep.cpp test_sweep_comparison.cpp
             LIBS vqgrasp::vqgrasp opencv_imgcodecs nlohmann_json::nlohmann_json)

# Faults: train_rggcnn2 killed at random moments, a full disk, one thread against two. They run
# the tools, so the tools must be built first. The slowest tests of the suite (KillAndResume: a
# minute, seven under ASan), so they start first.
vqg_add_test(test_train_faults SOURCES test_kill_resume.cpp test_disk_full.cpp
             test_thread_counts.cpp
             LIBS vqgrasp::vqgrasp nlohmann_json::nlohmann_json
             COST 1000)
add_dependencies(test_train_faults train_rggcnn2 make_synthetic_cornell evaluate_iou)

# train_rggcnn2 as a user runs it: a tiny synthetic set, one epoch per phase, then the files.
add_test(NAME tools.train_rggcnn2_end_to_end
         COMMAND ${CMAKE_COMMAND} -DTRAIN=$<TARGET_FILE:train_rggcnn2>
                 -DMAKE_DATA=$<TARGET_FILE:make_synthetic_cornell>
                 -DEVALUATE=$<TARGET_FILE:evaluate_iou>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/train_tool
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_train_tool.cmake)
set_tests_properties(tools.train_rggcnn2_end_to_end PROPERTIES TIMEOUT 600)

# sweep_ratios: a 2-model x 2-ratio x 1-seed sweep on tiny synthetic data, its resumption, then a
# 2-fold cross-validation of 8 more cells (hence the longer timeout, for the sanitized build),
# which compare_sweeps then compares with itself and with the first sweep.
add_test(NAME tools.sweep_ratios_tiny
         COMMAND ${CMAKE_COMMAND} -DSWEEP=$<TARGET_FILE:sweep_ratios>
                 -DCOMPARE=$<TARGET_FILE:compare_sweeps>
                 -DMAKE_DATA=$<TARGET_FILE:make_synthetic_cornell>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sweep_tool
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_sweep_tool.cmake)
set_tests_properties(tools.sweep_ratios_tiny PROPERTIES TIMEOUT 900)

# Data parallelism and the distributed sweep under mpirun (builds with VQG_WITH_MPI): each test
# launches its ranks with one thread each, also as root (Open MPI's documented variables).
if(VQG_WITH_MPI)
  set(VQG_MPIRUN ${MPIEXEC_EXECUTABLE} --oversubscribe --bind-to none)
  set(VQG_MPI_ENVIRONMENT OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 VQG_THREADS=1
                          VQG_DATA_DIR=${PROJECT_SOURCE_DIR}/data)
  # One process, then two: training over the ranks ends where one process ends.
  add_executable(test_data_parallel test_data_parallel.cpp)
  target_link_libraries(test_data_parallel PRIVATE GTest::gtest GTest::gtest_main vqgrasp::vqgrasp)
  target_include_directories(test_data_parallel PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
                                                        "${PROJECT_SOURCE_DIR}/tests")
  set_target_properties(test_data_parallel PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                      "${PROJECT_BINARY_DIR}/tests")
  vqg_configure_executable(test_data_parallel)
  foreach(ranks 1 2)
    add_test(NAME mpi.data_parallel_${ranks}_ranks
             COMMAND ${VQG_MPIRUN} -np ${ranks} $<TARGET_FILE:test_data_parallel>)
    set_tests_properties(mpi.data_parallel_${ranks}_ranks PROPERTIES
                         TIMEOUT 900 PROCESSORS ${ranks} ENVIRONMENT "${VQG_MPI_ENVIRONMENT}")
  endforeach()
  # sweep_ratios over two ranks: the cells of a one-process sweep, table1.json, resumption.
  add_test(NAME mpi.sweep_ratios_2_ranks
           COMMAND ${CMAKE_COMMAND} "-DMPIRUN=${VQG_MPIRUN}" -DSWEEP=$<TARGET_FILE:sweep_ratios>
                   -DMAKE_DATA=$<TARGET_FILE:make_synthetic_cornell>
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sweep_mpi
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_sweep_mpi.cmake)
  # A rank killed mid-run: the launch ends with an error in bounded time; --resume finishes.
  add_test(NAME mpi.rank_failure_and_resume
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rank_failure.sh "${MPIEXEC_EXECUTABLE}"
                   $<TARGET_FILE:train_rggcnn2> $<TARGET_FILE:make_synthetic_cornell>
                   ${CMAKE_CURRENT_BINARY_DIR}/rank_failure)
  set_tests_properties(mpi.sweep_ratios_2_ranks mpi.rank_failure_and_resume PROPERTIES
                       TIMEOUT 900 PROCESSORS 2 ENVIRONMENT "${VQG_MPI_ENVIRONMENT}")
endif()
