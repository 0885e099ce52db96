target_sources(vqgrasp PRIVATE allocator.cpp autograd.cpp batch_norm.cpp conv.cpp conv_direct.cpp conv_engine.cpp conv_kernels.cpp conv_phases.cpp conv_reference.cpp
                               dropout.cpp elementwise.cpp gradcheck.cpp index.cpp layout_twin.cpp loss.cpp matmul.cpp op_trace.cpp
                               pool.cpp profiler.cpp random.cpp reduce.cpp resize.cpp shape_ops.cpp tensor.cpp)
if(VQG_WITH_ONEDNN)
  target_sources(vqgrasp PRIVATE conv_onednn.cpp)
endif()
