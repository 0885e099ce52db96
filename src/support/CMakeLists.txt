target_sources(vqgrasp_support PRIVATE atomic_file.cpp build_info.cpp data_paths.cpp error.cpp progress.cpp
                                       threads.cpp)
target_compile_definitions(vqgrasp_support PRIVATE
  VQG_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VQG_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vqgrasp"
  VQG_BUILD_TYPE="$<CONFIG>")
