# A minimal project that uses an installed vqgrasp, as a downstream user would.
cmake_minimum_required(VERSION 3.20)
project(vqgrasp_consumer LANGUAGES CXX)
find_package(vqgrasp 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vqgrasp::vqgrasp vqgrasp::kinematics)
