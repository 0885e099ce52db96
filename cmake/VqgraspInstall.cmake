# Installation: headers, libraries, tools, data under share/vqgrasp, a CMake package with a version
# file (find_package(vqgrasp CONFIG)), the SuiteSparse and OpenCV finders it relies on, and
# pkg-config.
include(CMakePackageConfigHelpers)
set(VQG_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/vqgrasp")

install(DIRECTORY include/vqgrasp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "label" EXCLUDE)  # label: the tool's, not installed
install(DIRECTORY "${PROJECT_BINARY_DIR}/include/vqgrasp" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vqgrasp)

install(TARGETS ${VQG_LIBRARY_TARGETS} EXPORT vqgraspTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vqgraspTargets NAMESPACE vqgrasp:: DESTINATION ${VQG_CMAKE_INSTALL_DIR})

configure_package_config_file(cmake/vqgraspConfig.cmake.in
  "${PROJECT_BINARY_DIR}/vqgraspConfig.cmake" INSTALL_DESTINATION ${VQG_CMAKE_INSTALL_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/vqgraspConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/vqgraspConfig.cmake"
              "${PROJECT_BINARY_DIR}/vqgraspConfigVersion.cmake"
              cmake/FindSuiteSparse.cmake
              cmake/VqgraspOpenCV.cmake
        DESTINATION ${VQG_CMAKE_INSTALL_DIR})

set(VQG_PC_SPQR_LIBS "")
if(VQG_WITH_SPQR)
  set(VQG_PC_SPQR_LIBS "-lspqr -lcholmod -lsuitesparseconfig -llapack -lblas")
endif()
set(VQG_PC_MPI_LIBS "")
if(VQG_WITH_MPI)
  list(JOIN MPI_CXX_LIBRARIES " " VQG_PC_MPI_LIBS)
endif()
set(VQG_PC_ONEDNN_LIBS "")
if(VQG_WITH_ONEDNN)
  set(VQG_PC_ONEDNN_LIBS "-ldnnl")
endif()
get_target_property(vqg_opencv_include opencv_core INTERFACE_INCLUDE_DIRECTORIES)
set(VQG_OPENCV_PC_CFLAGS "")
foreach(vqg_dir IN LISTS vqg_opencv_include)
  string(APPEND VQG_OPENCV_PC_CFLAGS " -I${vqg_dir}")
endforeach()
set(VQG_OPENCV_PC_LIBS "")
foreach(vqg_module IN LISTS VQG_OPENCV_MODULES)
  string(APPEND VQG_OPENCV_PC_LIBS " -lopencv_${vqg_module}")
endforeach()
configure_file(cmake/vqgrasp.pc.in "${PROJECT_BINARY_DIR}/vqgrasp.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/vqgrasp.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
