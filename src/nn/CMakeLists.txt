target_sources(vqgrasp PRIVATE batch_norm2d.cpp conv2d.cpp conv_layer.cpp conv_transpose2d.cpp dropout.cpp init.cpp max_pool2d.cpp module.cpp
                               relu.cpp residual_block.cpp sequential.cpp state_dict.cpp trace.cpp
                               upsampling_bilinear2d.cpp vector_quantizer.cpp)
