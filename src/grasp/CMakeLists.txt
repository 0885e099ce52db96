# Grasp geometry and target maps (knows no data and no model).
target_sources(vqgrasp PRIVATE affine.cpp rectangle.cpp target_maps.cpp)
