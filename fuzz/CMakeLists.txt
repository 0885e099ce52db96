# libFuzzer targets, one per parser of outside input (-DVQG_FUZZ=ON with clang), and the program
# that writes their seed corpora with the library's own writers. scripts/fuzz.sh builds and runs
# them; docs/reliability.md has the commands and the counts.
set(VQG_FUZZ_TARGETS safetensors rectangle_file point_cloud prediction_file camera mapping
                     observations options)
foreach(target IN LISTS VQG_FUZZ_TARGETS)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE vqgrasp::vqgrasp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
  vqg_configure_executable(fuzz_${target})
endforeach()

add_executable(make_seed_corpora make_seed_corpora.cpp)
target_link_libraries(make_seed_corpora PRIVATE vqgrasp::vqgrasp)
set_target_properties(make_seed_corpora PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
vqg_configure_executable(make_seed_corpora)
