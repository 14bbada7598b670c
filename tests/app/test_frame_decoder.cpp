// The frame decoder process (app/frame_decoder.h): what it decodes equals cv::imread in
// this process; a decoder that aborts, crashes, exits, hangs or answers out of protocol is
// a DecoderError with its own stderr text, never the end of this process; the next request
// gets a new helper.
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "app/frame_decoder.h"
#include "app/input.h"
#include "tests/app/cli_runner.h"
#include "tests/app/polyglots.h"

namespace fs = std::filesystem;
using uwme::app::Decoded;
using uwme::app::DecoderError;
using uwme::app::FrameDecoder;

namespace {

fs::path dir_for(const std::string& name) { return uwme::test::fresh_dir("uwme_frame_decoder", name); }

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// A 37×23 test pattern of the given type (odd sizes: rows are not padded to words).
cv::Mat pattern(int type) {
  cv::Mat m(23, 37, type);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(CV_MAT_DEPTH(type) == CV_16U ? 65535 : 255));
  return m;
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// The message of the DecoderError `f` throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const DecoderError& e) {
    return e.what();
  }
  return "";
}

const fs::path kFake = UWME_FAKE_FRAME_DECODER;

void fake_mode(const char* mode) { ::setenv("UWME_FAKE_DECODER", mode, 1); }

}  // namespace

TEST(FrameDecoder, DecodesWhatOpenCvDecodesInProcess) {
  const fs::path dir = dir_for("formats");
  FrameDecoder decoder;
  struct Case {
    const char* name;
    int type;
  };
  for (const Case c : {Case{"grey.png", CV_8UC1}, Case{"deep.png", CV_16UC1}, Case{"colour.png", CV_8UC3},
                       Case{"alpha.png", CV_8UC4}, Case{"grey.tif", CV_8UC1}, Case{"deep.tif", CV_16UC1},
                       Case{"colour.bmp", CV_8UC3}, Case{"grey.pgm", CV_8UC1}, Case{"grey.jpg", CV_8UC1}}) {
    const fs::path file = dir / c.name;
    ASSERT_TRUE(cv::imwrite(file.string(), pattern(c.type))) << c.name;
    const cv::Mat expected = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(expected.empty()) << c.name;
    const Decoded d = decoder.read_image(file);
    EXPECT_TRUE(equal(d.image, expected)) << c.name << ": " << d.image.size() << " type " << d.image.type();
    EXPECT_EQ(d.diagnostics, "") << c.name;
  }
}

TEST(FrameDecoder, AFileNoDecoderTakesIsAnEmptyImageWithTheDecodersWords) {
  const fs::path dir = dir_for("unreadable");
  FrameDecoder decoder;
  write_bytes(dir / "text.png", "not a picture\n");
  EXPECT_TRUE(decoder.read_image(dir / "text.png").image.empty());
  // A PNG cut in half: libpng says why on stderr, and that comes back with the answer.
  std::vector<unsigned char> png;
  cv::imencode(".png", pattern(CV_8UC1), png);
  write_bytes(dir / "cut.png", std::string(png.begin(), png.begin() + static_cast<long>(png.size() / 2)));
  const Decoded cut = decoder.read_image(dir / "cut.png");
  EXPECT_TRUE(cut.image.empty());
  EXPECT_NE(cut.diagnostics, "");
  EXPECT_EQ(cut.diagnostics.find('\n'), std::string::npos) << cut.diagnostics;
  // ... and does not stick to the next request's answer.
  cv::imwrite((dir / "fine.png").string(), pattern(CV_8UC1));
  EXPECT_EQ(decoder.read_image(dir / "fine.png").diagnostics, "");
}

// The file fuzz_image_loader found: GDCM asserts on it. The assertion's text is kept.
TEST(FrameDecoder, AnAbortingDecoderIsAnErrorWithItsMessageAndTheNextFrameDecodes) {
  const fs::path dir = dir_for("polyglot");
  FrameDecoder decoder;
  write_bytes(dir / "frame_0001.png", uwme::test::jp2_dicom_polyglot());
  const std::string why = error_of([&] { decoder.read_image(dir / "frame_0001.png"); });
  EXPECT_NE(why.find("the decoder died of SIGABRT (Aborted)"), std::string::npos) << why;
  EXPECT_NE(why.find("Assertion"), std::string::npos) << why;
  EXPECT_NE(why.find("is.good()"), std::string::npos) << why;
  EXPECT_EQ(decoder.helper_pid(), -1);
  cv::imwrite((dir / "frame_0002.png").string(), pattern(CV_8UC1));
  const Decoded next = decoder.read_image(dir / "frame_0002.png");
  EXPECT_TRUE(equal(next.image, cv::imread((dir / "frame_0002.png").string(), cv::IMREAD_UNCHANGED)));
}

TEST(FrameDecoder, EveryWayAHelperCanFailIsAnErrorSayingWhichAndTheNextRequestGetsANewOne) {
  const fs::path dir = dir_for("fake");
  cv::imwrite((dir / "frame.png").string(), pattern(CV_8UC1));
  const cv::Mat expected = cv::imread((dir / "frame.png").string(), cv::IMREAD_UNCHANGED);
  struct Case {
    const char* mode;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases = {
      {"abort", {"died of SIGABRT (Aborted)", "reader.cxx:385: Assertion `is.good()' failed."}},
#ifdef __SANITIZE_ADDRESS__
      // AddressSanitizer catches the signal, reports and exits: its summary is the word.
      {"segv", {"the decoder exited with status 1", "SUMMARY: AddressSanitizer: SEGV"}},
#else
      {"segv", {"died of SIGSEGV (Segmentation fault)"}},
#endif
      {"exit7", {"the decoder exited with status 7"}},
      {"close", {"the decoder exited with status 0"}},
      {"hang", {"the decoder gave no answer in 0.7 s (stopped)"}},
      {"garbage", {"the decoder's answer is out of protocol"}},
  };
  for (const Case& c : cases) {
    FrameDecoder decoder(kFake, std::chrono::milliseconds(700));
    fake_mode(c.mode);
    const std::string why = error_of([&] { decoder.read_image(dir / "frame.png"); });
    for (const std::string& s : c.says) EXPECT_NE(why.find(s), std::string::npos) << c.mode << ": " << why;
    EXPECT_EQ(decoder.helper_pid(), -1) << c.mode << ": the helper is reaped";
    fake_mode("serve");
    EXPECT_TRUE(equal(decoder.read_image(dir / "frame.png").image, expected)) << "after " << c.mode;
    decoder.read_image(dir / "frame.png");  // the same helper serves on
  }
  ::unsetenv("UWME_FAKE_DECODER");
}

TEST(FrameDecoder, AHelperKilledBetweenRequestsIsNoticedOnTheNext) {
  const fs::path dir = dir_for("killed");
  cv::imwrite((dir / "frame.png").string(), pattern(CV_8UC1));
  FrameDecoder decoder;
  decoder.start();
  const pid_t pid = decoder.helper_pid();
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const std::string why = error_of([&] { decoder.read_image(dir / "frame.png"); });
  EXPECT_NE(why.find("died of SIGKILL"), std::string::npos) << why;
  EXPECT_FALSE(decoder.read_image(dir / "frame.png").image.empty());
  EXPECT_NE(decoder.helper_pid(), pid);
}

TEST(FrameDecoder, TheHelperEndsWithItsDecoder) {
  pid_t pid = -1;
  {
    FrameDecoder decoder;
    decoder.start();
    pid = decoder.helper_pid();
    ASSERT_GT(pid, 0);
  }
  // Reaped by the destructor: no such child any more.
  EXPECT_EQ(::waitpid(pid, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

TEST(FrameDecoder, AHelperThatCannotStartIsAnError) {
  FrameDecoder decoder("/nonexistent/uwme-frame-decoder");
  const std::string why = error_of([&] { decoder.start(); });
  EXPECT_NE(why.find("cannot start the frame decoder /nonexistent/uwme-frame-decoder"), std::string::npos) << why;
}

TEST(FrameDecoder, VideosAreReadThroughTheVideoHelper) {
  const fs::path dir = dir_for("video");
  const fs::path file = dir / "clip.avi";
  {
    cv::VideoWriter w(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25, cv::Size(37, 23),
                      false);
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 3; ++k) w.write(pattern(CV_8UC1));
  }
  cv::VideoCapture in_process(file.string(), cv::CAP_FFMPEG);
  int count = 0;
  // The image helper has no video I/O: it opens none.
  EXPECT_FALSE(FrameDecoder().open_video(file, &count));
  FrameDecoder decoder(FrameDecoder::default_video_helper());
  ASSERT_TRUE(decoder.open_video(file, &count));
  EXPECT_EQ(count, 3);
  for (int k = 0; k < 3; ++k) {
    cv::Mat expected;
    ASSERT_TRUE(in_process.read(expected));
    const auto frame = decoder.next_video_frame();
    ASSERT_TRUE(frame) << k;
    EXPECT_TRUE(equal(frame->image, expected)) << k;
  }
  EXPECT_FALSE(decoder.next_video_frame());
  write_bytes(dir / "noise.avi", "RIFF and nothing more");
  EXPECT_FALSE(decoder.open_video(dir / "noise.avi", &count));
}

// The extensions the tests hand to uwme-sim as frames are the ones the loader lists.
TEST(FrameDecoder, TheLoaderListsEveryFrameExtension) {
  const fs::path dir = dir_for("extensions");
  for (const std::string& ext : uwme::test::frame_extensions()) write_bytes(dir / ("f" + ext), "x");
  write_bytes(dir / "gt.csv", "frame\n");
  EXPECT_EQ(uwme::app::list_image_files(dir).size(), uwme::test::frame_extensions().size());
}
