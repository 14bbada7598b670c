// The frame decoders' way to OpenCV's image codecs, a module they load with dlopen the
// first time a frame is not one read_png can take (app/png_io.h): linking the codecs
// into the decoders would cost every run ~140 shared libraries at start-up (GDAL, GDCM,
// ...) to read PNG frames that libpng alone reads.
#include <opencv2/imgcodecs.hpp>

#include "app/frame_decoder.h"

// cv::imread(file, IMREAD_UNCHANGED) into *image; an OpenCV exception (a decoder's
// failure) leaves it empty. Any other exception goes on, as it did from cv::imread.
extern "C" __attribute__((visibility("default"))) void uwme_opencv_imread(const char* file,
                                                                           uwme::app::RawImage* image) {
  try {
    *image = uwme::app::raw_image(cv::imread(file, cv::IMREAD_UNCHANGED));
  } catch (const cv::Exception&) {
    *image = uwme::app::RawImage();
  }
}
