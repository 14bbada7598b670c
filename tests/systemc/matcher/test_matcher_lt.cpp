// The matcher's loosely-timed view (systemc_modules/matcher/matcher_lt.h) with a stand-in
// address generator: one window request per corner, in list order; each result the
// reference model's match_point on the centre and images the address generator gave;
// the first point starts after its window words + 8 fc clocks, and the last result
// comes N · T_PE + T_PPE + 2 fc clocks later, T_PE = 3389 for 15×15 in 29×29 (eq. 6.14).
#include <gtest/gtest.h>

#include <vector>

#include <opencv2/core.hpp>

#include "reference_model/timing.h"
#include "systemc_modules/address_generator/address_generator_lt.h"
#include "systemc_modules/matcher/matcher_lt.h"
#include "tests/systemc/lt_rig.h"

namespace {

using namespace uwme::tlmv;

struct Bench : sc_core::sc_module {
  uwme::MatchParams params;
  MatcherLt matcher;
  test::Initiator board{"board"};
  test::Recorder<WindowFetchLt> ag{"ag"};
  cv::Mat current, reference;
  std::vector<uwme::Corner> corners = {{40, 30, 0}, {60, 35, 0}, {80, 40, 0}, {100, 45, 0}};
  MatchFrameLt frame;
  sc_core::sc_time returned;

  SC_HAS_PROCESS(Bench);
  explicit Bench(const sc_core::sc_module_name& name)
      : sc_core::sc_module(name), matcher("matcher", params, 15.0e6), current(96, 160, CV_8UC1),
        reference(96, 160, CV_8UC1) {
    board.socket.bind(matcher.frame);
    matcher.windows.bind(ag.socket);
    cv::RNG rng(3);
    rng.fill(current, cv::RNG::UNIFORM, 0, 256);
    // The reference is the current image moved by (+2, +1) px.
    reference.setTo(0);
    current(cv::Rect(0, 0, 158, 95)).copyTo(reference(cv::Rect(2, 1, 158, 95)));
    ag.answer = [this](WindowFetchLt& w) {
      w.search_centre = w.point + cv::Point(1, 0);
      w.current = &current;
      w.reference = &reference;
      w.load_words = 100 + static_cast<std::uint64_t>(ag.got.size());
    };
    SC_THREAD(run);
  }
  void run() {
    frame.corners = &corners;
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    send(board.socket, frame, delay);
    returned = sc_core::sc_time_stamp() + delay;
  }
};

TEST(MatcherLt, WindowsFromTheAddressGeneratorReferenceResultsAndTheRtlsCycles) {
  Bench b("bench");
  sc_core::sc_start();
  const MatchFrameLt& f = b.frame;
  ASSERT_EQ(b.ag.got.size(), b.corners.size());
  ASSERT_EQ(f.results.size(), b.corners.size());
  for (std::size_t i = 0; i < b.corners.size(); ++i) {
    const cv::Point c(b.corners[i].x, b.corners[i].y);
    EXPECT_EQ(b.ag.got[i].point, c);
    const uwme::MatchResult r = uwme::match_point(b.current, b.reference, c, c + cv::Point(1, 0), b.params);
    EXPECT_EQ(f.results[i].rx, r.rx);
    EXPECT_EQ(f.results[i].ry, r.ry);
    EXPECT_EQ(f.results[i].score, r.score);
    EXPECT_EQ(f.results[i].rx, c.x + 2) << "the motion the reference was made with";
    EXPECT_EQ(f.results[i].ry, c.y + 1);
  }
  EXPECT_EQ(f.stall_cycles, 100u);
  EXPECT_EQ(f.fetch_cycles, 100u + 8u);
  EXPECT_EQ(f.cycles_per_point, 3389u);
  const auto t_ppe = static_cast<std::uint64_t>(uwme::timing::ppe_latency_cycles(15));
  EXPECT_EQ(f.match_cycles, 4u * 3389u + t_ppe + 2u);
  EXPECT_EQ(f.array_cycles, 3u * 3389u);
  const sc_core::sc_time t_fc = period_of(15.0e6);
  EXPECT_EQ(f.first_start, t_fc * 108.0);
  const double end_ns = (t_fc * static_cast<double>(108 + f.match_cycles)).to_seconds() * 1e9;
  EXPECT_NEAR(b.returned.to_seconds() * 1e9, end_ns, 0.01);
  EXPECT_EQ(b.matcher.points_started(), 4u);
  EXPECT_GE(b.matcher.syncs(), 1u);
}

}  // namespace
