# Trains RGGCNN2 for one epoch per phase on 6 synthetic images at 64x64 and checks the tool's
# JSON report, the last and best checkpoints, history.json and loss.png; then checks a usage error exits 2.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${MAKE_DATA} --out ${WORK_DIR}/data --count 6 --seed 2
                RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "make_synthetic_cornell failed: ${err}")
endif()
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
