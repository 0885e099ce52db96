# sweep_ratios over two ranks (${MPIRUN} -np 2): 2 models x 1 ratio x 2 seeds on 12 synthetic
# images (fold 0 of 4), so each rank runs one seed's phase 1; rank 0 three cells, rank 1 one. Its table1.json holds
# the cells of the same sweep run by one process, figure for figure; run again, it resumes: the
# cells are read back, one whose result was lost is scored again, nothing is trained anew.
include(${CMAKE_CURRENT_LIST_DIR}/synthetic_data.cmake)
make_synthetic_data(${WORK_DIR}/data 12 4)
set(arguments --data ${WORK_DIR}/data --split kfold:4:0 --models ggcnn2,rggcnn2 --ratios 0.5
              --seeds 2 --pretrain-epochs 1 --epochs 2 --batch 3 --crop 240 --size 64
              --workers 1 --val-share 0.2 --threads 1)
set(distributed ${MPIRUN} -np 2 ${SWEEP} ${arguments} --out ${WORK_DIR}/distributed)

function(run_sweep)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${ARGN} failed (${status}): ${err}")
  endif()
  set(err "${err}" PARENT_SCOPE)
endfunction()

# "model ratio seed accuracy labelled best_val" per cell of a table1.json, in order.
function(read_cells dir result)
  file(READ ${dir}/table1.json table)
  string(JSON count LENGTH "${table}" cells)
  set(cells "")
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    set(cell "")
    foreach(key model ratio seed accuracy labelled_images best_val_accuracy)
      string(JSON value GET "${table}" cells ${i} ${key})
      string(APPEND cell "${value} ")
    endforeach()
    list(APPEND cells "${cell}")
  endforeach()
  set(${result} "${cells}" PARENT_SCOPE)
endfunction()

run_sweep(${distributed})
string(REGEX MATCHALL "sweep_ratios: 2 models x 1 ratios x 2 seeds[^\n]*\\(2 ranks\\)" opening
       "${err}")
list(LENGTH opening openings)
if(NOT openings EQUAL 1)
  message(FATAL_ERROR "the opening line came ${openings} times, not once (rank 0): ${err}")
endif()
# The cells by work, a cascade's counting twice: seed 1's ggcnn2 to rank 0, its rggcnn2 to rank 1,
# then seed 2's ggcnn2 and (at equal work) its rggcnn2 to rank 0.
foreach(rank 0 1)
  if(rank EQUAL 0)
    set(cells 3)
  else()
    set(cells 1)
  endif()
  if(NOT err MATCHES "sweep rank ${rank}: ${cells}/${cells} cells done")
    message(FATAL_ERROR "rank ${rank} did not run ${cells} cells: ${err}")
  endif()
  math(EXPR seed "${rank} + 1")
  if(NOT err MATCHES "sweep rank ${rank}: phase 1 for seed ${seed}")
    message(FATAL_ERROR "rank ${rank} did not run phase 1 of seed ${seed}: ${err}")
  endif()
endforeach()
foreach(file table1.md table1.png pretrain-seed2/vqvae.safetensors
        rggcnn2-ratio0.5-seed2/result.json ggcnn2-ratio0.5-seed1/result.json)
  if(NOT EXISTS ${WORK_DIR}/distributed/${file})
    message(FATAL_ERROR "the distributed sweep did not write ${file}")
  endif()
endforeach()
read_cells(${WORK_DIR}/distributed distributed_cells)
list(LENGTH distributed_cells count)
if(NOT count EQUAL 4)
  message(FATAL_ERROR "table1.json has ${count} cells, not 4: ${distributed_cells}")
endif()

run_sweep(${SWEEP} ${arguments} --out ${WORK_DIR}/alone)
read_cells(${WORK_DIR}/alone alone_cells)
if(NOT distributed_cells STREQUAL alone_cells)
  message(FATAL_ERROR "two ranks and one process differ:\n${distributed_cells}\n${alone_cells}")
endif()

# Resume: rank 1's cell result lost, scored again from its run folder; nothing trained.
file(REMOVE ${WORK_DIR}/distributed/rggcnn2-ratio0.5-seed1/result.json)
run_sweep(${distributed})
if(err MATCHES "phase 1 for seed" OR err MATCHES "epoch 1/")
  message(FATAL_ERROR "the resumed sweep trained again: ${err}")
endif()
read_cells(${WORK_DIR}/distributed resumed_cells)
if(NOT resumed_cells STREQUAL alone_cells)
  message(FATAL_ERROR "the resumed sweep differs:\n${resumed_cells}\n${alone_cells}")
endif()
