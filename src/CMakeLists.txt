# The three libraries: support (errors, paths, threads, build info), kinematics (no tensors) and
# vqgrasp (tensors, networks, data, grasps, training, and robot: detection through kinematics).
# Each area adds its sources in its folder.
configure_file("${PROJECT_SOURCE_DIR}/include/vqgrasp/support/version.hpp.in"
               "${PROJECT_BINARY_DIR}/include/vqgrasp/support/version.hpp" @ONLY)
configure_file("${PROJECT_SOURCE_DIR}/include/vqgrasp/support/config.hpp.in"
               "${PROJECT_BINARY_DIR}/include/vqgrasp/support/config.hpp")

# OpenCV through its imported targets: core and imgproc appear in public headers, the rest not.
set(VQG_OPENCV_PUBLIC opencv_core opencv_imgproc)
set(VQG_OPENCV_PRIVATE opencv_imgcodecs opencv_photo)

add_library(vqgrasp_support)
add_library(vqgrasp::support ALIAS vqgrasp_support)
set_target_properties(vqgrasp_support PROPERTIES EXPORT_NAME support)
vqg_configure_library(vqgrasp_support)
# No public header of support needs Eigen (build_info reports its SIMD) or OpenMP (threads).
target_link_libraries(vqgrasp_support PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
add_subdirectory(support)
# The commit the binaries are built from (build_info's commit), looked up at every build.
set(VQG_SOURCE_COMMIT_FILE "${PROJECT_BINARY_DIR}/src/support/source_commit.cpp")
add_custom_target(vqgrasp_source_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUT=${VQG_SOURCE_COMMIT_FILE}
                          -P ${PROJECT_SOURCE_DIR}/cmake/WriteSourceCommit.cmake
                  BYPRODUCTS ${VQG_SOURCE_COMMIT_FILE}
                  COMMENT "Looking up the source commit" VERBATIM)
target_sources(vqgrasp_support PRIVATE ${VQG_SOURCE_COMMIT_FILE})
add_dependencies(vqgrasp_support vqgrasp_source_commit)

add_library(vqgrasp_kinematics)
add_library(vqgrasp::kinematics ALIAS vqgrasp_kinematics)
set_target_properties(vqgrasp_kinematics PROPERTIES EXPORT_NAME kinematics)
vqg_configure_library(vqgrasp_kinematics)
# Eigen is in the public headers; OpenCV only in the camera and mapping files' readers.
target_link_libraries(vqgrasp_kinematics PUBLIC vqgrasp_support Eigen3::Eigen
                                         PRIVATE opencv_core nlohmann_json::nlohmann_json)
if(VQG_WITH_SPQR)
  target_link_libraries(vqgrasp_kinematics PRIVATE SuiteSparse::SPQR)
endif()
vqg_precompile_headers(vqgrasp_kinematics <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>
                       <nlohmann/json.hpp>)

add_library(vqgrasp)
add_library(vqgrasp::vqgrasp ALIAS vqgrasp)
set_target_properties(vqgrasp PROPERTIES EXPORT_NAME vqgrasp)
vqg_configure_library(vqgrasp)
# Eigen (core/tensor.hpp) and OpenCV's core and imgproc (grasp, data) are in public headers, and
# kinematics in robot's.
target_link_libraries(vqgrasp PUBLIC vqgrasp_support vqgrasp_kinematics Eigen3::Eigen
                                     ${VQG_OPENCV_PUBLIC}
                              PRIVATE ${VQG_OPENCV_PRIVATE} OpenMP::OpenMP_CXX
                                      nlohmann_json::nlohmann_json)
if(VQG_WITH_ONEDNN)
  target_link_libraries(vqgrasp PRIVATE DNNL::dnnl)  # behind core's convolution dispatch only
endif()
vqg_precompile_headers(vqgrasp <Eigen/Core> <opencv2/core.hpp> <opencv2/imgproc.hpp>
                       <nlohmann/json.hpp>)

# Areas of the libraries, in dependency order (see docs/architecture.md).
foreach(area IN ITEMS kinematics core io nn optim grasp models data detect train robot)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()

# The labelling tool's library (docs/labelling.md): above data and detect, with the HTTP server;
# linked into vqgrasp_label and its tests, not installed (so the package needs no cpp-httplib).
if(VQG_WITH_LABEL)
  add_library(vqgrasp_labelling STATIC)
  add_library(vqgrasp::labelling ALIAS vqgrasp_labelling)
  vqg_configure_library(vqgrasp_labelling)
  target_link_libraries(vqgrasp_labelling PUBLIC vqgrasp
                                      PRIVATE opencv_imgcodecs nlohmann_json::nlohmann_json
                                              vqgrasp_httplib)
  add_subdirectory(label)
endif()

set(VQG_LIBRARY_TARGETS vqgrasp_support vqgrasp_kinematics vqgrasp PARENT_SCOPE)
