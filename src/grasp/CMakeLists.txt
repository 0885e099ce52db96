# Grasp geometry, target maps, the metric, post-processing, peaks and overlays (OpenCV only:
# knows no data and no model).
target_sources(vqgrasp PRIVATE affine.cpp rectangle.cpp target_maps.cpp)
target_sources(vqgrasp PRIVATE iou.cpp metric.cpp)
target_sources(vqgrasp PRIVATE post_process.cpp detect.cpp)
target_sources(vqgrasp PRIVATE overlay.cpp grasp_report.cpp)
