# The synthetic underwater sequence generator: ground truth checked against the pixels.
uwme_add_gtest(test_stimuli
  SOURCES test_stimuli.cpp
  LIBS uwme_stimuli opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d
  TIMEOUT 120)
