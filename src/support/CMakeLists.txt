target_sources(vqgrasp_support PRIVATE atomic_file.cpp build_info.cpp data_paths.cpp error.cpp progress.cpp
                                       threads.cpp)
# One communicator: over MPI, or the single process of a build without it.
if(VQG_WITH_MPI)
  target_sources(vqgrasp_support PRIVATE communicator_mpi.cpp)
  target_link_libraries(vqgrasp_support PRIVATE MPI::MPI_CXX)
else()
  target_sources(vqgrasp_support PRIVATE communicator_serial.cpp)
endif()
target_compile_definitions(vqgrasp_support PRIVATE
  VQG_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VQG_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vqgrasp"
  VQG_BUILD_TYPE="$<CONFIG>")
