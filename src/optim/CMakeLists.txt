target_sources(vqgrasp PRIVATE adam.cpp factory.cpp optimizer.cpp sgd.cpp)
