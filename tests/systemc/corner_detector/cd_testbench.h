#pragma once
// Test harness of the RTL corner detector: a video source (pixel clock, hsync, vsync,
// active with optional random gaps), a corner sink checking the output protocol, and a
// "lane" bundling clock, signals, source, DUT and sink so that several DUTs of different
// configurations run side by side in one simulation (SystemC elaborates once).
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/corner_detector.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/corner_detector/corner_detector.h"

namespace uwme::rtl::test {

// The P format of the executable: the tests that compare with the reference model are
// built twice, once per format (UWME_CD_P_FORMAT_FLOAT=1: PFormat::Float).
#if defined(UWME_CD_P_FORMAT_FLOAT) && UWME_CD_P_FORMAT_FLOAT
constexpr PFormat kTestPFormat = PFormat::Float;
#else
constexpr PFormat kTestPFormat = PFormat::Saturate;
#endif

// A detector configuration of the tests' tables (P format: kTestPFormat).
inline CornerDetectorParams detector_params(int w, int h, int n, SpeMode mode, int lambda, int margin,
                                            int p_bits = 34) {
  CornerDetectorParams p;
  p.corner.p_format = kTestPFormat;
  p.width = w;
  p.height = h;
  p.corner.n_points = n;
  p.corner.spe_mode = mode;
  p.corner.lambda = lambda;
  p.corner.margin = margin;
  p.corner.p_bits = p_bits;
  return p;
}

struct VideoTiming {
  int samples_per_line = 512;  // clocks per line (without gaps)
  int lines_per_field = 312;
  int h_start = 70;            // clocks from hsync to the first active pixel
  int v_start = 20;            // lines from vsync to the first active line
  double gap_probability = 0;  // chance of an idle clock before an active pixel
};

// Drives pixel_i / active_i / hsync_i / vsync_i from a sequence of grey frames, one
// field per frame; idle after the last. Written on each rising edge, sampled by the DUT
// on the next one.
class VideoSource : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_out<std::uint8_t> pixel_o{"pixel_o"};
  sc_core::sc_out<bool> active_o{"active_o"};
  sc_core::sc_out<bool> hsync_o{"hsync_o"};
  sc_core::sc_out<bool> vsync_o{"vsync_o"};

  UWME_SC_HAS_PROCESS(VideoSource);
  VideoSource(const sc_core::sc_module_name& name, std::vector<cv::Mat> frames, VideoTiming timing,
              unsigned seed)
      : sc_core::sc_module(name), frames_(std::move(frames)), t_(timing), rng_(seed) {
    SC_METHOD(on_clock);
    sensitive << clk_i.pos();
    dont_initialize();
  }
  bool done() const { return field_ >= frames_.size(); }
  std::uint64_t clocks() const { return clocks_; }

 private:
  void build_line() {
    pattern_.clear();
    pattern_.push_back(-2);  // hsync (and vsync on line 0)
    const int active_line = line_ - t_.v_start;
    const cv::Mat& f = frames_[field_];
    for (int i = 1; i < t_.h_start; ++i) pattern_.push_back(-1);
    int used = t_.h_start;
    if (active_line >= 0 && active_line < f.rows) {
      std::bernoulli_distribution gap(t_.gap_probability);
      for (int x = 0; x < f.cols; ++x) {
        while (t_.gap_probability > 0 && gap(rng_)) pattern_.push_back(-1);
        pattern_.push_back(x);
      }
      used += f.cols;
    }
    for (int i = used; i < t_.samples_per_line; ++i) pattern_.push_back(-1);
    pos_ = 0;
  }
  void on_clock() {
    ++clocks_;
    if (done()) {
      if (!idle_) {
        active_o.write(false);
        hsync_o.write(false);
        vsync_o.write(false);
        idle_ = true;
      }
      return;
    }
    if (pos_ >= pattern_.size()) {
      if (started_ && ++line_ == t_.lines_per_field) {
        line_ = 0;
        if (++field_ >= frames_.size()) {
          on_clock_idle();
          return;
        }
      }
      started_ = true;
      build_line();
    }
    const int s = pattern_[pos_++];
    hsync_o.write(s == -2);
    vsync_o.write(s == -2 && line_ == 0);
    const bool act = s >= 0;
    active_o.write(act);
    if (act) pixel_o.write(frames_[field_].at<std::uint8_t>(line_ - t_.v_start, s));
  }
  void on_clock_idle() {
    active_o.write(false);
    hsync_o.write(false);
    vsync_o.write(false);
    idle_ = true;
  }

  std::vector<cv::Mat> frames_;
  VideoTiming t_;
  std::mt19937 rng_;
  std::size_t field_ = 0;
  int line_ = 0;
  bool started_ = false, idle_ = false;
  std::vector<int> pattern_;
  std::size_t pos_ = 0;
  std::uint64_t clocks_ = 0;
};

struct FieldResult {
  std::vector<Corner> corners;   // x, y from the address, p, address
  std::uint32_t count = 0;       // corner_count_o at field_done_o
  bool last_ok = true;           // corner_last_o exactly with the final entry
  bool consecutive = true;       // entries on consecutive clocks
  sc_core::sc_time done_time;
};

// Collects the corner lists and checks the output protocol.
class CornerSink : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk_i{"clk_i"};
  sc_core::sc_in<bool> active_i{"active_i"};
  sc_core::sc_in<bool> corner_valid_i{"corner_valid_i"};
  sc_core::sc_in<std::uint32_t> corner_addr_i{"corner_addr_i"};
  sc_core::sc_in<std::uint64_t> corner_p_i{"corner_p_i"};
  sc_core::sc_in<bool> corner_last_i{"corner_last_i"};
  sc_core::sc_in<bool> field_done_i{"field_done_i"};
  sc_core::sc_in<std::uint32_t> corner_count_i{"corner_count_i"};

  UWME_SC_HAS_PROCESS(CornerSink);
  CornerSink(const sc_core::sc_module_name& name, int width, std::size_t record_active)
      : sc_core::sc_module(name), width_(width), record_active_(record_active) {
    SC_METHOD(on_clock);
    sensitive << clk_i.pos();
    dont_initialize();
  }
  std::vector<FieldResult> fields;
  std::vector<sc_core::sc_time> active_edges;  // first record_active_ active clock edges

 private:
  void on_clock() {
    if (active_i.read() && active_edges.size() < record_active_) active_edges.push_back(sc_core::sc_time_stamp());
    const bool valid = corner_valid_i.read();
    const bool last = corner_last_i.read();
    const bool done = field_done_i.read();
    if (valid) {
      if (!cur_.corners.empty() && !prev_valid_) cur_.consecutive = false;
      const std::uint32_t a = corner_addr_i.read();
      Corner c;
      c.address = a;
      c.x = static_cast<int>(a % static_cast<std::uint32_t>(width_));
      c.y = static_cast<int>(a / static_cast<std::uint32_t>(width_));
      c.p = corner_p_i.read();
      cur_.corners.push_back(c);
      if (last != done) cur_.last_ok = false;
    } else if (last) {
      cur_.last_ok = false;
    }
    if (done) {
      if (valid && !last) cur_.last_ok = false;
      cur_.count = corner_count_i.read();
      cur_.done_time = sc_core::sc_time_stamp();
      fields.push_back(cur_);
      cur_ = FieldResult{};
    }
    prev_valid_ = valid;
  }
  int width_;
  std::size_t record_active_;
  FieldResult cur_;
  bool prev_valid_ = false;
};

// One DUT with its clock, stimulus and sink.
struct Lane {
  Lane(const std::string& name, const CornerDetectorParams& p, const std::vector<cv::Mat>& frames,
       const sc_core::sc_time& period, const VideoTiming& timing, unsigned seed, std::size_t record_active = 0)
      : params(p),
        images(frames),
        clk((name + "_clk").c_str(), period),
        pixel((name + "_pixel").c_str()),
        active((name + "_active").c_str()),
        hsync((name + "_hsync").c_str()),
        vsync((name + "_vsync").c_str()),
        valid((name + "_valid").c_str()),
        addr((name + "_addr").c_str()),
        pval((name + "_p").c_str()),
        last((name + "_last").c_str()),
        done((name + "_done").c_str()),
        count((name + "_count").c_str()),
        source((name + "_src").c_str(), frames, timing, seed),
        dut(name.c_str(), p),
        sink((name + "_sink").c_str(), p.width, record_active) {
    source.clk_i(clk);
    source.pixel_o(pixel);
    source.active_o(active);
    source.hsync_o(hsync);
    source.vsync_o(vsync);
    dut.clk_i(clk);
    dut.pixel_i(pixel);
    dut.active_i(active);
    dut.hsync_i(hsync);
    dut.vsync_i(vsync);
    dut.corner_valid_o(valid);
    dut.corner_addr_o(addr);
    dut.corner_p_o(pval);
    dut.corner_last_o(last);
    dut.field_done_o(done);
    dut.corner_count_o(count);
    sink.clk_i(clk);
    sink.active_i(active);
    sink.corner_valid_i(valid);
    sink.corner_addr_i(addr);
    sink.corner_p_i(pval);
    sink.corner_last_i(last);
    sink.field_done_i(done);
    sink.corner_count_i(count);
  }
  bool finished() const { return sink.fields.size() >= images.size(); }

  CornerDetectorParams params;
  std::vector<cv::Mat> images;
  sc_core::sc_clock clk;
  sc_core::sc_signal<std::uint8_t> pixel;
  sc_core::sc_signal<bool> active, hsync, vsync;
  sc_core::sc_signal<bool> valid;
  sc_core::sc_signal<std::uint32_t> addr;
  sc_core::sc_signal<std::uint64_t> pval;
  sc_core::sc_signal<bool> last, done;
  sc_core::sc_signal<std::uint32_t> count;
  VideoSource source;
  CornerDetector dut;
  CornerSink sink;
};

// Runs until every lane has all its fields (or the time limit); returns wall seconds.
inline double run_lanes(const std::vector<Lane*>& lanes, const sc_core::sc_time& limit) {
  const auto t0 = std::chrono::steady_clock::now();
  const sc_core::sc_time step(1, sc_core::SC_MS);
  while (sc_core::sc_time_stamp() < limit) {
    bool all = true;
    for (const Lane* l : lanes) all = all && l->finished();
    if (all) break;
    sc_core::sc_start(step);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --- Images ---------------------------------------------------------------------------
inline std::string source_dir() { return UWME_SOURCE_DIR; }

inline cv::Mat load_grey(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  return m;
}

// Centre crop (or resize if smaller) to w × h.
inline cv::Mat fit(const cv::Mat& grey, int w, int h) {
  if (grey.empty()) return grey;
  cv::Mat src = grey;
  if (src.cols < w || src.rows < h) {
    const double s = std::max(static_cast<double>(w) / src.cols, static_cast<double>(h) / src.rows);
    cv::resize(src, src, cv::Size(), s, s, cv::INTER_AREA);
  }
  const int x0 = (src.cols - w) / 2, y0 = (src.rows - h) / 2;
  return src(cv::Rect(x0, y0, w, h)).clone();
}

inline cv::Mat shrink(const cv::Mat& grey, int w, int h) {
  cv::Mat out;
  cv::resize(grey, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  return out;
}

inline cv::Mat random_noise(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_8UC1);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(d(rng));
  return m;
}

// Random grey rectangles with mild noise: realistic corners.
inline cv::Mat random_blocks(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat m(h, w, CV_8UC1, cv::Scalar(std::uniform_int_distribution<int>(0, 255)(rng)));
  std::uniform_int_distribution<int> gx(0, w - 1), gy(0, h - 1), gs(4, std::max(5, w / 6)), gv(0, 255);
  for (int i = 0; i < 60; ++i)
    cv::rectangle(m, cv::Rect(gx(rng), gy(rng), gs(rng), gs(rng)), cv::Scalar(gv(rng)), cv::FILLED);
  std::uniform_int_distribution<int> noise(-3, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(m.at<std::uint8_t>(y, x) + noise(rng));
  return m;
}

// Exactly periodic squares: many equal P values (tie rule).
inline cv::Mat checkerboard(int w, int h, int square) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = ((x / square + y / square) % 2) ? 200 : 40;
  return m;
}

// Checkerboard whose contrast grows band by band down the image: within a band many
// corners have the same P, and each later band displaces them, so displaced entries
// meet equal ones further down the SPE array (the address tie rule).
inline cv::Mat contrast_bands(int w, int h, int square, int band_rows) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const int contrast = 6 + 5 * (y / band_rows);
    for (int x = 0; x < w; ++x)
      m.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(((x / square + y / square) % 2) ? 128 + contrast : 128 - contrast);
  }
  return m;
}

// Two checker patches on a flat background, the lower one of three times the contrast:
// the upper patch's corners come in groups of equal P, and every lower corner (larger P,
// later address) displaces them, so a displaced entry meets equal ones further down
// the SPE array and must stay ahead of them (earlier address). Fewer than 100 corners.
inline cv::Mat tie_then_larger(int w, int h) {
  cv::Mat m(h, w, CV_8UC1, cv::Scalar(128));
  const int s = std::max(8, w / 14);
  auto patch = [&](int x0, int y0, int contrast) {
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 4; ++i)
        cv::rectangle(m, cv::Rect(x0 + i * s, y0 + j * s, s, s), cv::Scalar((i + j) % 2 ? 128 + contrast : 128 - contrast),
                      cv::FILLED);
  };
  patch(w / 6, h / 6, 10);
  patch(w / 6, h / 2 + h / 8, 30);
  return m;
}

inline cv::Mat single_square(int w, int h) {
  cv::Mat m(h, w, CV_8UC1, cv::Scalar(30));
  cv::rectangle(m, cv::Rect(w / 3, h / 3, w / 4, h / 4), cv::Scalar(220), cv::FILLED);
  return m;
}

}  // namespace uwme::rtl::test
