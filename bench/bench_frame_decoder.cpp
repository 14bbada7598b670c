// What decoding each frame in uwme-frame-decoder (app/frame_decoder.h) costs beside
// cv::imread in this process, on the same files: a frame of the shipped sequence (an
// 8-bit grey 420×288 PNG, what uwme-sim reads most) and the same frame as 16-bit colour
// (six times the bytes to cross the socket). docs/performance.md has the figures.
#include <chrono>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/frame_decoder.h"

namespace fs = std::filesystem;

namespace {

const fs::path& grey_frame() {
  static const fs::path f = fs::path(UWME_SOURCE_DIR) / "stimuli/default/frame_0001.png";
  return f;
}

const fs::path& deep_colour_frame() {
  static const fs::path f = [] {
    const fs::path p = fs::temp_directory_path() / "uwme_bench_frame_decoder_16bit_colour.png";
    cv::Mat grey = cv::imread(grey_frame().string(), cv::IMREAD_GRAYSCALE), colour, deep;
    cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
    colour.convertTo(deep, CV_16UC3, 257.0);
    cv::imwrite(p.string(), deep);
    return p;
  }();
  return f;
}

void in_process(benchmark::State& state, const fs::path& file) {
  for (auto _ : state) {
    cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    benchmark::DoNotOptimize(m.data);
  }
}

void in_helper(benchmark::State& state, const fs::path& file) {
  uwme::app::FrameDecoder decoder;
  decoder.start();
  for (auto _ : state) {
    uwme::app::Decoded d = decoder.read_image(file);
    benchmark::DoNotOptimize(d.image.data);
  }
}

// As FrameSource reads a folder: the next file asked for as soon as one is collected, so
// that it decodes while the caller works on this one (here: as long as decoding takes, the
// simulation of a frame being longer than that in every model).
void in_helper_ahead(benchmark::State& state, const fs::path& file) {
  uwme::app::FrameDecoder decoder;
  decoder.start();
  decoder.prefetch_image(file);
  for (auto _ : state) {
    uwme::app::Decoded d = decoder.read_image(file);
    decoder.prefetch_image(file);
    benchmark::DoNotOptimize(d.image.data);
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(state.range(0));
    while (std::chrono::steady_clock::now() < until) {
    }
  }
}

void BM_ImreadInProcess_Grey8(benchmark::State& s) { in_process(s, grey_frame()); }
void BM_FrameDecoder_Grey8(benchmark::State& s) { in_helper(s, grey_frame()); }
void BM_FrameDecoderAhead_Grey8(benchmark::State& s) { in_helper_ahead(s, grey_frame()); }
// The caller's work alone, to subtract.
void BM_Work(benchmark::State& state) {
  for (auto _ : state) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(state.range(0));
    while (std::chrono::steady_clock::now() < until) {
    }
  }
}
void BM_ImreadInProcess_Colour16(benchmark::State& s) { in_process(s, deep_colour_frame()); }
void BM_FrameDecoder_Colour16(benchmark::State& s) { in_helper(s, deep_colour_frame()); }

// Starting the helper: once per uwme-sim run.
void BM_FrameDecoderStart(benchmark::State& state) {
  for (auto _ : state) {
    uwme::app::FrameDecoder decoder;
    decoder.start();
    decoder.read_image(grey_frame());
  }
}

}  // namespace

BENCHMARK(BM_ImreadInProcess_Grey8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameDecoder_Grey8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Work)->Arg(5000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameDecoderAhead_Grey8)->Arg(5000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ImreadInProcess_Colour16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameDecoder_Colour16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrameDecoderStart)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
