# libFuzzer targets, one per parser of outside input (-DVQG_FUZZ=ON with clang), and the programs
# that write their seed corpora with the libraries' own writers. scripts/fuzz.sh builds and runs
# them; docs/reliability.md has the commands and the counts.

# vqg_add_fuzz_target(NAME LIB): fuzz_NAME.cpp linked with LIB and libFuzzer's main.
function(vqg_add_fuzz_target name lib)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
  vqg_configure_executable(fuzz_${name})
endfunction()

foreach(name IN ITEMS safetensors rectangle_file point_cloud prediction_file options
                    torch_checkpoint)
  vqg_add_fuzz_target(${name} vqgrasp::vqgrasp)
endforeach()
foreach(name IN ITEMS camera mapping observations)
  vqg_add_fuzz_target(${name} vqgrasp::kinematics)
endforeach()

if(TARGET vqgrasp_labelling)
  vqg_add_fuzz_target(label_request vqgrasp::labelling)
  target_link_libraries(fuzz_label_request PRIVATE opencv_imgcodecs)
endif()

foreach(program IN ITEMS make_seed_corpora make_kinematics_seed_corpora)
  add_executable(${program} ${program}.cpp)
  set_target_properties(${program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
  vqg_configure_executable(${program})
endforeach()
target_link_libraries(make_seed_corpora PRIVATE vqgrasp::vqgrasp)
target_link_libraries(make_kinematics_seed_corpora PRIVATE vqgrasp::kinematics)
