# The host's algorithms (thesis 4.2.2, 4.4): texture outlier rejection, homography
# estimation, the mosaic and its controller. Plain C++ (no SystemC).
add_library(uwme_host
  homography.cpp
  texture.cpp
  mosaic.cpp
  mosaic_controller.cpp
  host_software.cpp
  subpixel.cpp
  reacquire.cpp)
target_include_directories(uwme_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_host PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d opencv_video)
