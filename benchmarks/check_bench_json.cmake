# Runs vqgrasp_bench --json (one workload in this process, then all of them through child
# processes) at 32x32 and checks every record's keys and their order (p50 <= p90, rates > 0) and
# the measured FMA peak.
cmake_minimum_required(VERSION 3.20)

function(check_report label)
  cmake_parse_arguments(ARG "" "" "ARGS;EXPECT_RECORDS" ${ARGN})
  execute_process(COMMAND ${BENCH} --json --size 32 --repetitions 3 --threads 1 ${ARG_ARGS}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${label}: vqgrasp_bench exited ${rc}: ${err}")
  endif()
  string(JSON peak GET "${out}" peak gflops)
  if(NOT peak GREATER 0)
    message(FATAL_ERROR "${label}: the FMA peak is ${peak}: ${out}")
  endif()
  string(JSON records LENGTH "${out}" results)
  if(NOT records EQUAL ARG_EXPECT_RECORDS)
    message(FATAL_ERROR "${label}: ${records} records, expected ${ARG_EXPECT_RECORDS}: ${out}")
  endif()
  math(EXPR last "${records} - 1")
  foreach(i RANGE ${last})
    foreach(key model workload batch ms_per_image ms_per_image_min ms_per_image_runs p50_ms
                p90_ms gflop_per_image gflops fraction_of_matmul matmul_gflops fraction_of_peak
                peak_rss_mib peak_tensor_mib peak_tensor_and_cache_mib)
      string(JSON value ERROR_VARIABLE missing GET "${out}" results ${i} ${key})
      if(missing)
        message(FATAL_ERROR "${label}: record ${i} has no '${key}': ${out}")
      endif()
      set(${key} "${value}")
    endforeach()
    if(NOT p50_ms EQUAL ms_per_image OR p90_ms LESS p50_ms OR ms_per_image_min GREATER p50_ms)
      message(FATAL_ERROR "${label}: record ${i}: min ${ms_per_image_min}, p50 ${p50_ms}, "
                          "p90 ${p90_ms}, median ${ms_per_image} are out of order")
    endif()
    if(NOT matmul_gflops GREATER 0 OR NOT gflops GREATER 0 OR NOT fraction_of_peak GREATER 0)
      message(FATAL_ERROR "${label}: record ${i}: rates ${gflops} and ${matmul_gflops}, "
                          "share of the peak ${fraction_of_peak}")
    endif()
  endforeach()
endfunction()

check_report("one workload" ARGS --model ggcnn2 --workload inference EXPECT_RECORDS 1)
check_report("one detection" ARGS --model rggcnn2 --workload detect EXPECT_RECORDS 1)
check_report("one prediction from a file" ARGS --model ggcnn2 --workload predict EXPECT_RECORDS 1)
check_report("every model" EXPECT_RECORDS 21)
