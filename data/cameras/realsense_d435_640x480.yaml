%YAML:1.0
---
# Intel RealSense D435 colour stream at 640x480: nominal intrinsics of the OV2740 colour sensor as
# librealsense reports them for this mode (about 69 x 42 degrees field of view; the factory
# distortion model of the colour stream is Brown-Conrady with zero coefficients). Keys as
# OpenCV's calibration sample writes them. Replace with your own camera's calibration.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 615.0, 0., 320.0, 0., 615.0, 240.0, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
