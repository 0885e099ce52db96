# sweep_ratios as a user runs it: 2 models x 2 ratios x 1 seed on 12 synthetic images at 64x64
# (fold 0 of 4 tested: 9 training, 3 test images). Checks table1.md (a row per model, the
# paper's RGGCNN2 figure beside its cell), table1.json (4 cells, phase 1 once) and table1.png;
# then that a second run resumes: every finished cell is read back, and a cell whose result was
# lost is scored again from its run folder without training anew; then a 2-fold cross-validation
# (pooled and paired rows over all 12 images, --finished-only, --folds with --split refused),
# compared by compare_sweeps with itself (no discordant image; the cell whose result is gone
# pooled over its one finished fold) and with the first sweep (no cell in common: an error).
include(${CMAKE_CURRENT_LIST_DIR}/synthetic_data.cmake)
make_synthetic_data(${WORK_DIR}/data 12 4)
set(sweep ${SWEEP} --data ${WORK_DIR}/data --split kfold:4:0 --models ggcnn2,rggcnn2
          --ratios 0.1,0.5 --pretrain-epochs 1 --epochs 2 --batch 3 --crop 240 --size 64
          --workers 1 --val-share 0.2 --out ${WORK_DIR}/sweep --threads 1)
execute_process(COMMAND ${sweep} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "sweep_ratios failed (${status}): ${err}")
endif()
if(NOT err MATCHES "sweep: 4/4 cells done; rggcnn2 ratio 0.5 seed 1: [0-9.]+% on 3 test images")
  message(FATAL_ERROR "no progress per cell: ${err}")
endif()
foreach(file table1.md table1.json table1.png pretrain-seed1/vqvae.safetensors
        rggcnn2-ratio0.1-seed1/best.safetensors ggcnn2-ratio0.5-seed1/result.json)
  if(NOT EXISTS ${WORK_DIR}/sweep/${file})
    message(FATAL_ERROR "sweep_ratios did not write ${file}")
  endif()
endforeach()
file(READ ${WORK_DIR}/sweep/table1.md md)
if(NOT md MATCHES "\\| model \\| 0.1 \\| 0.5 \\|" OR NOT md MATCHES "\\| ggcnn2 \\|"
   OR NOT md MATCHES "\\| rggcnn2 \\| [0-9.]+ \\([0-9.]+–[0-9.]+\\) \\[83.1\\] \\|")
  message(FATAL_ERROR "unexpected table1.md:\n${md}")
endif()
file(READ ${WORK_DIR}/sweep/table1.json table)
string(JSON cells LENGTH "${table}" cells)
string(JSON pretrain LENGTH "${table}" pretrain)
string(JSON test_images GET "${table}" test_images)
string(JSON paper GET "${table}" summary 2 paper_percent)
if(NOT cells EQUAL 4 OR NOT pretrain EQUAL 1 OR NOT test_images EQUAL 3 OR NOT paper EQUAL 83.1)
  message(FATAL_ERROR "unexpected table1.json: ${table}")
endif()

# Resume: all cells read back; then one cell's result lost, scored again without training.
file(READ ${WORK_DIR}/sweep/ggcnn2-ratio0.5-seed1/result.json before)
file(REMOVE ${WORK_DIR}/sweep/ggcnn2-ratio0.5-seed1/result.json)
execute_process(COMMAND ${sweep} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the resumed sweep failed (${status}): ${err}")
endif()
if(err MATCHES "phase 1 for seed" OR err MATCHES "epoch 1/")
  message(FATAL_ERROR "the resumed sweep trained again: ${err}")
endif()
file(READ ${WORK_DIR}/sweep/ggcnn2-ratio0.5-seed1/result.json after)
string(JSON accuracy_before GET "${before}" accuracy)
string(JSON accuracy_after GET "${after}" accuracy)
if(NOT accuracy_before EQUAL accuracy_after)
  message(FATAL_ERROR "the rescored cell changed: ${before} vs ${after}")
endif()
execute_process(COMMAND ${SWEEP} --ratios 0,0.5 RESULT_VARIABLE status OUTPUT_QUIET
                ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "--ratios")
  message(FATAL_ERROR "a ratio of 0 should be a usage error (exit 2), got ${status}: ${err}")
endif()

# Cross-validation as a user runs it: 2 folds x 2 models x 2 ratios of the 12 images. Every cell
# pools all 12 test images over its folds; each cascade-baseline pair's four counts add up to 12.
set(folds ${SWEEP} --data ${WORK_DIR}/data --folds 2 --models ggcnn2,rggcnn2 --ratios 0.5,1
          --pretrain-epochs 1 --epochs 1 --batch 3 --crop 240 --size 64 --workers 1
          --val-share 0.2 --out ${WORK_DIR}/folds --threads 1)
execute_process(COMMAND ${folds} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "sweep_ratios --folds 2 failed (${status}): ${err}")
endif()
if(NOT err MATCHES "x 2 folds on 6 training and 12 test images per fold and in all"
   OR NOT err MATCHES "phase 1 for seed 1 fold 2 on 6 training images"
   OR NOT out MATCHES "rggcnn2 against ggcnn2 at ratio 1 seed 1: [0-9]+ images only")
  message(FATAL_ERROR "unexpected cross-validation output:\n${out}\n${err}")
endif()
file(READ ${WORK_DIR}/folds/table1.json table)
string(JSON cells LENGTH "${table}" cells)
string(JSON pooled LENGTH "${table}" pooled)
string(JSON paired LENGTH "${table}" paired)
if(NOT cells EQUAL 8 OR NOT pooled EQUAL 4 OR NOT paired EQUAL 2)
  message(FATAL_ERROR "expected 8 cells, 4 pooled and 2 paired rows: ${table}")
endif()
foreach(i 0 1 2 3)
  string(JSON images GET "${table}" pooled ${i} images)
  string(JSON done GET "${table}" pooled ${i} folds)
  if(NOT images EQUAL 12 OR NOT done EQUAL 2)
    message(FATAL_ERROR "pooled row ${i} has ${images} images over ${done} folds: ${table}")
  endif()
endforeach()
foreach(i 0 1)
  set(sum 0)
  foreach(key both only_cascade only_baseline neither)
    string(JSON n GET "${table}" paired ${i} ${key})
    math(EXPR sum "${sum} + ${n}")
  endforeach()
  if(NOT sum EQUAL 12)
    message(FATAL_ERROR "paired row ${i} counts ${sum} images, not 12: ${table}")
  endif()
endforeach()
execute_process(COMMAND ${folds} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR err MATCHES "phase 1 for seed" OR err MATCHES "epoch 1/")
  message(FATAL_ERROR "the finished cross-validation ran again (${status}): ${err}")
endif()
# --finished-only on a study with one cell's result gone: the table holds the 7 others and
# nothing is trained.
file(REMOVE ${WORK_DIR}/folds/ggcnn2-ratio1-seed1-fold2/result.json)
execute_process(COMMAND ${folds} --finished-only RESULT_VARIABLE status OUTPUT_QUIET
                ERROR_VARIABLE err)
file(READ ${WORK_DIR}/folds/table1.json table)
string(JSON cells LENGTH "${table}" cells)
if(NOT status EQUAL 0 OR NOT cells EQUAL 7 OR err MATCHES "epoch 1/"
   OR EXISTS ${WORK_DIR}/folds/ggcnn2-ratio1-seed1-fold2/result.json)
  message(FATAL_ERROR "--finished-only should report 7 cells and train none (${status}): ${err}")
endif()
execute_process(COMMAND ${SWEEP} --folds 2 --split image RESULT_VARIABLE status OUTPUT_QUIET
                ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "--folds and --split")
  message(FATAL_ERROR "--folds with --split should be a usage error (exit 2), got ${status}: ${err}")
endif()

# compare_sweeps on the cross-validation against itself: every pooled row pairs each image with
# itself (0 / 0 discordant, p 1, no option differs); ggcnn2 at ratio 1 lost fold 2's result above.
execute_process(COMMAND ${COMPARE} ${WORK_DIR}/folds ${WORK_DIR}/folds --first-label a
                        --second-label b --out ${WORK_DIR}/compare.md
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${WORK_DIR}/compare.md written)
if(NOT status EQUAL 0 OR NOT out STREQUAL written
   OR NOT out MATCHES "\\| ggcnn2 \\| 0.5 \\| 1 \\| 1, 2 \\| 12 \\| [0-9.]+ % \\([0-9.]+-[0-9.]+\\), [0-9]+ \\| [^|]+ \\| 0 / 0 \\| 1 \\|"
   OR NOT out MATCHES "\\| ggcnn2 \\| 1 \\| 1 \\| 1 \\| 6 \\|"
   OR NOT out MATCHES "- rggcnn2 at ratio 1, seed 1: none")
  message(FATAL_ERROR "compare_sweeps of a sweep with itself (${status}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${COMPARE} ${WORK_DIR}/folds ${WORK_DIR}/sweep RESULT_VARIABLE status
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 1 OR NOT err MATCHES "no finished cell in common")
  message(FATAL_ERROR "compare_sweeps of sweeps without a common cell (${status}): ${err}")
endif()

# The image-wise protocol: folds of the 12 images shuffled with a seed, GGCNN2 trained 2 epochs
# with a snapshot after the first, its figures from the last checkpoint, every checkpoint also
# scored on 3 other images: the budget curve and the out-of-domain table are written, and the
# table names the shuffled folds.
execute_process(COMMAND ${MAKE_DATA} --out ${WORK_DIR}/other --count 3 --seed 9
                RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "make_synthetic_cornell failed: ${err}")
endif()
set(image_wise ${SWEEP} --data ${WORK_DIR}/data --folds 2 --fold-seed 3 --models ggcnn2
               --ratios 0.5 --epochs 2 --batches-per-epoch 2 --batch 3 --crop 240 --size 64 --workers 1
               --val-share 0.2
               --snapshot-epochs 1 --score-checkpoint last --out-of-domain ${WORK_DIR}/other
               --out ${WORK_DIR}/image_wise --threads 1)
execute_process(COMMAND ${image_wise} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the image-wise sweep failed (${status}): ${err}")
endif()
file(READ ${WORK_DIR}/image_wise/table1.md md)
file(READ ${WORK_DIR}/image_wise/budget.md budget)
file(READ ${WORK_DIR}/image_wise/table1_out_of_domain.md ood)
if(NOT md MATCHES "shuffled with seed 3" OR NOT md MATCHES "from each cell's last checkpoint"
   OR NOT budget MATCHES "\\| 1 \\| 2 \\| [0-9.]+ \\| [0-9]+/12 = "
   OR NOT ood MATCHES "on all 3 images of `other`"
   OR NOT EXISTS ${WORK_DIR}/image_wise/budget.png
   OR NOT EXISTS ${WORK_DIR}/image_wise/ggcnn2-ratio0.5-seed1-fold2/snapshot-epoch1.safetensors)
  message(FATAL_ERROR "unexpected image-wise report:\n${md}\n${budget}\n${ood}")
endif()
execute_process(COMMAND ${image_wise} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR err MATCHES "epoch 1/")
  message(FATAL_ERROR "the finished image-wise sweep ran again (${status}): ${err}")
endif()
execute_process(COMMAND ${SWEEP} --fold-seed 3 RESULT_VARIABLE status OUTPUT_QUIET
                ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "--fold-seed needs --folds")
  message(FATAL_ERROR "--fold-seed without --folds should be a usage error, got ${status}: ${err}")
endif()
