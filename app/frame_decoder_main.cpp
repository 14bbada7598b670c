// uwme-frame-decoder: the process in which uwme-sim's image frames are decoded
// (app/frame_decoder.h), with OpenCV's image codecs only. Started by FrameDecoder;
// not meant to be run by hand.
#include "app/frame_decoder.h"

int main(int argc, char** argv) { return uwme::app::decoder_helper_main(argc, argv, nullptr); }
