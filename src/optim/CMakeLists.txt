target_sources(vqgrasp PRIVATE adam.cpp optimizer.cpp sgd.cpp)
