# Detection with a trained model and its evaluation over a dataset: above data and models.
target_sources(vqgrasp PRIVATE detection_window.cpp detector.cpp evaluation.cpp prediction_files.cpp
                               width_calibration.cpp)
