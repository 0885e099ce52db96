# Detection with a trained model and its evaluation over a dataset: above data and models.
target_sources(vqgrasp PRIVATE checkpoint_conversion.cpp detection_window.cpp detector.cpp
                               evaluation.cpp prediction_files.cpp uncertainty.cpp
                               width_calibration.cpp)
