# The three libraries: support (errors, paths, threads, build info), kinematics (no tensors) and
# vqgrasp (tensors, networks, data, grasps, training). Each area adds its sources in its folder.
configure_file("${PROJECT_SOURCE_DIR}/include/vqgrasp/support/version.hpp.in"
               "${PROJECT_BINARY_DIR}/include/vqgrasp/support/version.hpp" @ONLY)

add_library(vqgrasp_support)
add_library(vqgrasp::support ALIAS vqgrasp_support)
set_target_properties(vqgrasp_support PROPERTIES EXPORT_NAME support)
vqg_configure_library(vqgrasp_support)
target_link_libraries(vqgrasp_support PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
if(VQG_WITH_SPQR)
  target_compile_definitions(vqgrasp_support PUBLIC VQG_WITH_SPQR=1)
endif()
add_subdirectory(support)

add_library(vqgrasp_kinematics)
add_library(vqgrasp::kinematics ALIAS vqgrasp_kinematics)
set_target_properties(vqgrasp_kinematics PROPERTIES EXPORT_NAME kinematics)
vqg_configure_library(vqgrasp_kinematics)
target_link_libraries(vqgrasp_kinematics PUBLIC vqgrasp_support Eigen3::Eigen ${OpenCV_LIBS}
                                         PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(vqgrasp_kinematics SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
if(VQG_WITH_SPQR)
  target_link_libraries(vqgrasp_kinematics PRIVATE SuiteSparse::SPQR)
endif()

add_library(vqgrasp)
add_library(vqgrasp::vqgrasp ALIAS vqgrasp)
set_target_properties(vqgrasp PROPERTIES EXPORT_NAME vqgrasp)
vqg_configure_library(vqgrasp)
target_link_libraries(vqgrasp PUBLIC vqgrasp_support vqgrasp_kinematics Eigen3::Eigen
                              ${OpenCV_LIBS} PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(vqgrasp SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Areas of the libraries, in dependency order (see docs/architecture.md).
foreach(area IN ITEMS kinematics core io nn optim grasp models data detect train)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()

set(VQG_LIBRARY_TARGETS vqgrasp_support vqgrasp_kinematics vqgrasp PARENT_SCOPE)
