// Fuzz target: the sequence loader (app/input.h) on one file of any bytes. The first
// byte picks the extension OpenCV decodes it by (png, jpg, tif, bmp, pgm) and whether
// frames are resized; the rest is the file, the second frame of a two-frame folder
// whose first frame is valid. Every frame is read as uwme-sim run does, decoded in
// uwme-frame-decoder; only InputError may come out (a decoder that aborts is one).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "app/input.h"

namespace fs = std::filesystem;

namespace {

// UWME_FUZZ_WORK_DIR (scripts/fuzz.sh's reproducible runs: the paths, and so the
// coverage of the code that handles them, the same in every run), else a folder of this
// process's own.
const fs::path& folder() {
  static const fs::path dir = [] {
    const char* work = std::getenv("UWME_FUZZ_WORK_DIR");
    const fs::path d = work && *work ? fs::path(work)
                                     : fs::temp_directory_path() / ("uwme_fuzz_loader_" + std::to_string(::getpid()));
    fs::create_directories(d);
    cv::imwrite((d / "frame_0000.png").string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(90)));
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".png", ".jpg", ".tif", ".bmp", ".pgm"};
  const fs::path& dir = folder();
  for (const char* ext : kExtensions) fs::remove(dir / (std::string("frame_0001") + ext));
  const fs::path file = dir / (std::string("frame_0001") + kExtensions[data[0] % 5]);
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data) + 1, static_cast<std::streamsize>(size - 1));
  try {
    uwme::app::FrameSource source(dir, cv::Size(32, 24), (data[0] / 5) % 2 == 1);
    uwme::app::FrameNotes notes;
    while (source.next(&notes)) {
    }
  } catch (const uwme::app::InputError&) {
    // bad input, reported as such
  }
  return 0;
}
