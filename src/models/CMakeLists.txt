target_sources(vqgrasp PRIVATE cascade.cpp checkpoint.cpp factory.cpp ggcnn.cpp ggcnn2.cpp grconvnet3.cpp model.cpp
                               onnx_export.cpp torch_import.cpp
                               options_json.cpp registry.cpp summary.cpp vqvae.cpp)
