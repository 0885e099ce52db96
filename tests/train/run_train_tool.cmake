# Trains RGGCNN2 for one epoch per phase on 6 synthetic images at 64x64 and checks the tool's
# JSON report, the last and best checkpoints, history.json and loss.png; then checks a usage error
# exits 2. Then, as a user would: a run stopped after its first epoch and resumed with --resume
# (other options refused with it); GGCNN2 trained with --crop 200 --size 224 and with --input
# depth, each evaluated by evaluate_iou with no flags (the preprocessing comes from the checkpoint;
# a contradicting --size is a usage error). Last, --precision bf16 through a run, its resumption
# and evaluate_iou, and a bad --precision refused.
include(${CMAKE_CURRENT_LIST_DIR}/synthetic_data.cmake)
make_synthetic_data(${WORK_DIR}/data 6 2)
execute_process(COMMAND ${TRAIN} --data ${WORK_DIR}/data --split all --labelled-ratio 0.5
                        --pretrain-epochs 1 --epochs 1 --batch 3 --crop 240 --size 64
                        --out ${WORK_DIR}/run --json --threads 1
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "train_rggcnn2 failed (${status}): ${err}")
endif()
string(JSON labelled GET "${out}" labelled_images)
string(JSON unlabelled GET "${out}" unlabelled_images)
string(JSON phase0 GET "${out}" history 0 phase)
string(JSON phase1 GET "${out}" history 1 phase)
string(JSON validated ERROR_VARIABLE no_validation GET "${out}" history 1 metrics val_accuracy)
# The default validation share holds back 1 of the 6 images; half of the other 5 (rounded) are
# labelled.
if(NOT labelled EQUAL 3 OR NOT unlabelled EQUAL 2 OR NOT phase0 STREQUAL "pretrain"
   OR NOT phase1 STREQUAL "grasp" OR no_validation)
  message(FATAL_ERROR "unexpected report: ${out}")
endif()
foreach(file last.safetensors best.safetensors history.json loss.png)
  if(NOT EXISTS ${WORK_DIR}/run/${file})
    message(FATAL_ERROR "train_rggcnn2 did not write ${file}")
  endif()
endforeach()
execute_process(COMMAND ${TRAIN} --labelled-ratio 0 RESULT_VARIABLE status ERROR_VARIABLE err
                OUTPUT_QUIET)
if(NOT status EQUAL 2 OR NOT err MATCHES "labelled-ratio")
  message(FATAL_ERROR "a ratio of 0 should be a usage error (exit 2), got ${status}: ${err}")
endif()

# A tool run with one step: prints stderr and fails unless the exit status is `expected`.
function(run_step expected)
  execute_process(COMMAND ${ARGN} --threads 1 RESULT_VARIABLE status OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT status EQUAL ${expected})
    message(FATAL_ERROR "expected exit ${expected}, got ${status}: ${ARGN}\n${err}")
  endif()
  set(step_out "${out}" PARENT_SCOPE)
  set(step_err "${err}" PARENT_SCOPE)
endfunction()

# Stopped after epoch 1 (phase 1), resumed to the end.
set(common --data ${WORK_DIR}/data --split all --labelled-ratio 0.5 --batch 3 --crop 240
           --size 64 --workers 1)
run_step(0 ${TRAIN} ${common} --pretrain-epochs 1 --epochs 2 --stop-after 1 --out ${WORK_DIR}/r)
if(NOT step_err MATCHES "stopped after 1 epochs; continue with --resume")
  message(FATAL_ERROR "no stop message: ${step_err}")
endif()
run_step(2 ${TRAIN} --resume ${WORK_DIR}/r --epochs 5)
if(NOT step_err MATCHES "--epochs cannot be given with --resume")
  message(FATAL_ERROR "--epochs with --resume: ${step_err}")
endif()
run_step(0 ${TRAIN} --resume ${WORK_DIR}/r --json)
string(JSON epochs LENGTH "${step_out}" history)
string(JSON last_phase GET "${step_out}" history 2 phase)
if(NOT epochs EQUAL 3 OR NOT last_phase STREQUAL "grasp" OR NOT step_err MATCHES "resumed from")
  message(FATAL_ERROR "the resumed run should end with 3 epochs: ${step_out}\n${step_err}")
endif()
file(READ ${WORK_DIR}/r/history.json history)
string(JSON grasp_rate GET "${history}" phases grasp images_per_second)
if(NOT grasp_rate GREATER 0)
  message(FATAL_ERROR "history.json has no images per second for phase 2: ${history}")
endif()

# The preprocessing travels with the model.
foreach(case "crop;--crop;200;--size;224" "depth;--input;depth;--crop;240;--size;64")
  list(GET case 0 name)
  list(SUBLIST case 1 -1 flags)
  run_step(0 ${TRAIN} --data ${WORK_DIR}/data --split image --model ggcnn2 --epochs 1 --batch 3
           --workers 1 ${flags} --out ${WORK_DIR}/${name})
  run_step(0 ${EVALUATE} --data ${WORK_DIR}/data --checkpoint ${WORK_DIR}/${name} --json)
  string(JSON images GET "${step_out}" images)
  if(name STREQUAL "crop")
    set(expected "ggcnn2 from .*: rgb input, 200-pixel window resized to 224, width scale 150")
  else()
    set(expected "ggcnn2 from .*: depth input, 240-pixel window resized to 64")
  endif()
  if(NOT step_err MATCHES "${expected}" OR NOT images GREATER 0)
    message(FATAL_ERROR "evaluate_iou on the ${name} run: ${step_err}\n${step_out}")
  endif()
endforeach()
run_step(2 ${EVALUATE} --data ${WORK_DIR}/data --checkpoint ${WORK_DIR}/crop --size 300)
if(NOT step_err MATCHES "trained with input_size 224, not 300")
  message(FATAL_ERROR "a contradicting --size: ${step_err}")
endif()

# --precision: bf16 where the CPU has it (the report and the checkpoint say so, evaluate_iou
# scores in it), else fp32 in one line (recorded as fp32); kept on --resume; another value
# refused naming the choices.
run_step(0 ${TRAIN} --data ${WORK_DIR}/data --split image --model ggcnn2 --epochs 2 --batch 3
         --crop 240 --size 64 --workers 1 --stop-after 1 --precision bf16 --json
         --out ${WORK_DIR}/bf16)
string(JSON precision GET "${step_out}" precision)
string(REGEX MATCHALL "bf16 asked for, but [^\n]*run in fp32" fallback "${step_err}")
list(LENGTH fallback fallback_lines)
if(NOT (precision STREQUAL "bf16" AND fallback_lines EQUAL 0)
   AND NOT (precision STREQUAL "fp32" AND fallback_lines EQUAL 1))
  message(FATAL_ERROR "--precision bf16: precision ${precision}, ${fallback_lines} fallback "
                      "lines: ${step_err}")
endif()
run_step(2 ${TRAIN} --resume ${WORK_DIR}/bf16 --precision fp32)
if(NOT step_err MATCHES "--precision cannot be given with --resume")
  message(FATAL_ERROR "--precision with --resume: ${step_err}")
endif()
run_step(0 ${TRAIN} --resume ${WORK_DIR}/bf16 --json)
string(JSON resumed_precision GET "${step_out}" precision)
if(NOT resumed_precision STREQUAL precision)
  message(FATAL_ERROR "resumed in ${resumed_precision}, not ${precision}: ${step_out}")
endif()
run_step(0 ${EVALUATE} --data ${WORK_DIR}/data --checkpoint ${WORK_DIR}/bf16 --precision bf16
         --json)
foreach(tool ${TRAIN} ${EVALUATE})
  run_step(2 ${tool} --precision fp16)
  if(NOT step_err MATCHES "--precision: fp16 not in {fp32,bf16}")
    message(FATAL_ERROR "--precision fp16: ${step_err}")
  endif()
endforeach()
