# Runs COMMAND (no arguments) and checks its exit status is EXPECTED_EXIT and that its stderr
# contains EXPECTED_TEXT.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE status ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT status EQUAL EXPECTED_EXIT)
  message(FATAL_ERROR "exit status ${status}, expected ${EXPECTED_EXIT}; stderr: ${err}")
endif()
string(FIND "${err}" "${EXPECTED_TEXT}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "stderr lacks '${EXPECTED_TEXT}': ${err}")
endif()
