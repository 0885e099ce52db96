# make_synthetic_data(dir count seed): the tool tests' synthetic Cornell-format folder, written by
# make_synthetic_cornell (${MAKE_DATA}) into an emptied ${WORK_DIR}.
function(make_synthetic_data dir count seed)
  file(REMOVE_RECURSE "${WORK_DIR}")
  execute_process(COMMAND ${MAKE_DATA} --out ${dir} --count ${count} --seed ${seed}
                  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "make_synthetic_cornell failed: ${err}")
  endif()
endfunction()
