# Grasp geometry and target maps (knows no data and no model).
target_sources(vqgrasp PRIVATE affine.cpp rectangle.cpp target_maps.cpp)
target_sources(vqgrasp PRIVATE iou.cpp metric.cpp)
target_sources(vqgrasp PRIVATE post_process.cpp detect.cpp)
target_sources(vqgrasp PRIVATE prediction_files.cpp evaluation.cpp)
target_sources(vqgrasp PRIVATE image_selection.cpp overlay.cpp)
target_sources(vqgrasp PRIVATE detector.cpp grasp_report.cpp)
