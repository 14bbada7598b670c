#pragma once
// Files that look like two image formats at once, for the tests of the frame input.
//
// OpenCV's cv::imread asks its decoders in a fixed order whether they take a file, each by
// its own signature: most look at the first bytes, the DICOM decoder (GDCM) at "DICM" at
// byte 128. A file that starts like one frame format and carries DICOM's mark therefore
// reaches GDCM whenever its own format's decoder comes after GDCM's in that order or
// declines the file (in Debian's OpenCV 4.6: JPEG 2000, OpenEXR, and WebP with a RIFF
// size that does not fit), and GDCM aborts on a malformed one.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace uwme::test {

// The 133 bytes fuzz_image_loader found: a JPEG 2000 signature box, PNG chunk fragments,
// "DICM" at byte 128; GDCM asserts (`is.good()`) on them and aborts.
inline std::string jp2_dicom_polyglot() {
  static const unsigned char kBytes[] = {
      0x00, 0x00, 0x00, 0x0c, 0x6a, 0x50, 0x20, 0x20, 0x0d, 0x0a, 0x87, 0x0a, 0x49, 0x44, 0xff, 0xff, 0xff,
      0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x6b, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
      0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
      0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00,
      0xf8, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00, 0x00, 0x28, 0x00, 0x44, 0x49, 0x43, 0x4d, 0x00, 0x00, 0x1e,
      0x08, 0x00, 0x00, 0x00, 0x00, 0x7b, 0xb6, 0x03, 0x01, 0x00, 0x00, 0x01, 0x38, 0x49, 0x99, 0xff, 0xff,
      0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0xf8,
      0x49, 0x48, 0x44, 0x52, 0x00, 0x00, 0x00, 0x28, 0x00, 0x44, 0x49, 0x43, 0x4d, 0x00};
  return std::string(reinterpret_cast<const char*>(kBytes), sizeof kBytes);
}

// `signature`, then the same body as the file above from byte 12 on: "DICM" at byte 128
// (the signature's own bytes overwrite the start of the body).
inline std::string dicom_polyglot(std::string_view signature) {
  std::string file = jp2_dicom_polyglot();
  file.replace(0, signature.size(), signature);
  return file;
}

// Every frame format the loader accepts (app/input.cpp's frame_format), by a signature
// that names it, each made a polyglot with DICOM.
inline std::vector<std::pair<std::string, std::string>> dicom_polyglots() {
  using namespace std::string_view_literals;
  return {
      {"JPEG 2000 (JP2 box)", jp2_dicom_polyglot()},
      {"JPEG 2000 (J2K codestream)", dicom_polyglot("\xff\x4f\xff\x51"sv)},
      {"OpenEXR", dicom_polyglot("\x76\x2f\x31\x01"sv)},
      {"PNG", dicom_polyglot("\x89PNG\r\n\x1a\n"sv)},
      {"JPEG", dicom_polyglot("\xff\xd8\xff\xe0"sv)},
      {"TIFF (little-endian)", dicom_polyglot("II*\0"sv)},
      {"TIFF (big-endian)", dicom_polyglot("MM\0*"sv)},
      {"BigTIFF", dicom_polyglot("II+\0"sv)},
      {"BMP", dicom_polyglot("BM"sv)},
      {"PGM", dicom_polyglot("P5\n"sv)},
      {"PFM", dicom_polyglot("Pf\n"sv)},
      {"WebP", dicom_polyglot("RIFF\x7d\0\0\0WEBPVP8 "sv)},
      {"Radiance HDR", dicom_polyglot("#?RADIANCE\n"sv)},
      {"Sun raster", dicom_polyglot("\x59\xa6\x6a\x95"sv)},
  };
}

// Every extension the loader reads as a frame (app/input.cpp's has_image_extension), and
// some of them in capitals (it takes any case).
inline std::vector<std::string> frame_extensions() {
  return {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".pgm", ".ppm", ".pbm", ".pnm", ".webp",
          ".exr", ".jp2", ".hdr", ".pfm", ".sr",  ".ras", ".pxm", ".PNG", ".JPG", ".TIFF", ".Jp2"};
}

}  // namespace uwme::test
