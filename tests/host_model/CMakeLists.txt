# The host's algorithms: homography, texture rejection, mosaic and its controller.
uwme_add_gtest(test_host_model
  SOURCES
    test_homography.cpp
    test_texture.cpp
    test_mosaic.cpp
    test_controller.cpp
    test_host_software.cpp
    test_anchors.cpp
    test_subpixel.cpp
  LIBS uwme_host opencv_imgcodecs)
