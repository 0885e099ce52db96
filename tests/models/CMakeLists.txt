vqg_add_test(test_models SOURCES test_models.cpp test_pytorch_models.cpp test_checkpoint.cpp
                         test_torch_import.cpp
             LIBS vqgrasp::vqgrasp)
# ONNX export, checked by OpenCV's DNN module (the tests' one use of it).
vqg_find_opencv(dnn)
vqg_add_test(test_onnx_export SOURCES test_onnx_export.cpp
             LIBS vqgrasp::vqgrasp opencv_dnn opencv_imgcodecs)
# The tool on dougsm's released GG-CNN2, imported first.
set(vqg_released "${VQG_SHARED_DATA_DIR}/pretrained/dougsm_ggcnn/ggcnn2_epoch_50_cornell_statedict.pt")
if(EXISTS "${vqg_released}")
  add_test(NAME tools.export_onnx
           COMMAND sh -c "$<TARGET_FILE:import_checkpoint> --model ggcnn2 '${vqg_released}' \
$1/ggcnn2.safetensors && $<TARGET_FILE:export_onnx> $1/ggcnn2.safetensors $1/ggcnn2.onnx && \
test -s $1/ggcnn2.onnx" sh ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(tools.export_onnx PROPERTIES
                       PASS_REGULAR_EXPRESSION "export_onnx: ggcnn2 on \\[1, 1, 300, 300\\] -> ")
  # train_rggcnn2 --init fine-tunes the imported network on real depth images.
  add_test(NAME tools.train_rggcnn2_init_from_released
           COMMAND sh -c "$<TARGET_FILE:import_checkpoint> --model ggcnn2 '${vqg_released}' \
$1/released.safetensors && $<TARGET_FILE:train_rggcnn2> --model ggcnn2 --init \
$1/released.safetensors --input depth --data '${VQG_SHARED_DATA_DIR}/cornell/01' --epochs 1 \
--batches-per-epoch 2 --batch 2 --crop 300 --size 96 --threads 1 --out $1/init_run && \
test -s $1/init_run/last.safetensors" sh ${CMAKE_CURRENT_BINARY_DIR})
endif()

# skumra's released GR-ConvNet3, imported and scored on the 20 real images of cornell/01 with its
# own preprocessing (RGB-D, 224 x 224): 16 of 20 here; at least 14 on any machine's rounding.
set(vqg_grconvnet "${VQG_SHARED_DATA_DIR}/pretrained/skumra_grconvnet/cornell-randsplit-rgbd-grconvnet3-drop1-ch16_epoch_30_iou_0.97")
if(EXISTS "${vqg_grconvnet}")
  add_test(NAME tools.grconvnet3_released_scores_cornell
           COMMAND sh -c "$<TARGET_FILE:import_checkpoint> --model grconvnet3 '${vqg_grconvnet}' $1/grconvnet3.safetensors >/dev/null && $<TARGET_FILE:evaluate_iou> --checkpoint $1/grconvnet3.safetensors --data '${VQG_SHARED_DATA_DIR}/cornell/01' --split all --json" sh
                   ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(tools.grconvnet3_released_scores_cornell PROPERTIES
                       PASS_REGULAR_EXPRESSION "\"images\":20,.*\"successes\":(1[4-9]|20),")
endif()
# GR-ConvNet3 trains with train_rggcnn2 on RGB-D like the other models, and its checkpoint scores.
add_test(NAME tools.train_rggcnn2_grconvnet3
         COMMAND sh -c "$<TARGET_FILE:train_rggcnn2> --model grconvnet3 --input rgbd --data '${VQG_SHARED_DATA_DIR}/cornell/01' --epochs 1 --batches-per-epoch 2 --batch 2 --crop 224 --size 64 --threads 1 --out $1/grconvnet3_run && $<TARGET_FILE:evaluate_iou> --checkpoint $1/grconvnet3_run/last.safetensors --data '${VQG_SHARED_DATA_DIR}/cornell/01'" sh
                 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(tools.train_rggcnn2_grconvnet3 PROPERTIES
                     PASS_REGULAR_EXPRESSION "accuracy [0-9.]+% \\(95% CI")

# The tool's model summary (training itself is tested in tests/train).
add_test(NAME tools.train_rggcnn2_describe_ggcnn
         COMMAND train_rggcnn2 --describe ggcnn)
set_tests_properties(tools.train_rggcnn2_describe_ggcnn PROPERTIES
                     PASS_REGULAR_EXPRESSION "\ntotal parameters: 67604\n$")
add_test(NAME tools.train_rggcnn2_describe_ggcnn2_json
         COMMAND train_rggcnn2 --describe ggcnn2 --json)
set_tests_properties(tools.train_rggcnn2_describe_ggcnn2_json PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"total_parameters\":70548}")
