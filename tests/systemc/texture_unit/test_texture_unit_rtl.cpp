// The texture unit's RTL view (systemc_modules/texture_unit/texture_unit.h) against the
// reference model (reference_model/texture_unit.h): every output (similarity, kept,
// outside, zero_variance, last, threshold) equal to run_texture_unit bit for bit, the
// compute clocks equal to texture_frame_cycles, the words fetched equal to
// texture_patch_words of both patches of every pair in the set, every clock of a frame's
// stage accounted for, and the stage equal to texture_stage_clocks' closed form but for
// the measured first fetch (every later fetch hidden behind the compute: no wait for a
// patch beyond the first), that first fetch within its documented spread of
// texture_first_fetch_cycles. Benches, side by side in one elaboration:
//   aero        aero1.jpg at 420×288 (a flat square pasted in) and a rotated, shifted copy
//               as reference: pairs at the corners and borders, outside pairs, flat
//               (zero-variance) pairs, an empty frame, a frame whose last pair is outside,
//               a frame of outside pairs only; out_ready_i with back-pressure;
//   gaps/awake  the same frames with idle clocks before each frame, sleeping and clocked
//               on every edge: the same transfers at the same edges;
//   bounds      the largest energy windows whose widths fit 64 bits with the default m
//               and s (L5S5: w = 39, L3L3: w = 77) on 0/255 patterns that drive the
//               energies to their largest, beside a flat half (the largest variances);
//   odd         210×144 (a width that is not a multiple of 4) at odd pixel bases with
//               3-word bursts: the same values, the words eq. 6.11 addresses;
//   stddev, posmean, negmean  aero with the other statistics (StdDev: the energies' Li
//               roots), E5S5/E5L5/E3E3, a window margin of 2.5 px (real bounds);
//   sweep       one pair a frame at random positions, its current patch whole: the first
//               fetch at the default (the first frame's is kTextureFirstFetchOverheadCycles');
//   small       m = 3, w = 3: a fetch longer than a patch's compute, not hidden — the
//               stall reported in fetch_wait_cycles(), the values unchanged.
// The datapath's registers: the largest |F|, energy, Da/Db and root the unit held are
// within texture_unit_geometry's widths, reached at the bounds, and its largest energy
// is the largest of the reference's energies of the pairs it computed (a datapath that
// does not compute them holds none).
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/bit_widths.h"
#include "reference_model/texture_unit.h"
#include "tests/systemc/texture_unit/texture_bench.h"
#include "tests/systemc/texture_unit/texture_scenes.h"

namespace {

using uwme::TextureUnitInput;
using uwme::TextureUnitParams;
using uwme::test::TextureBench;
using uwme::test::Scene;
using uwme::test::aero_scene;
using uwme::test::bounds_scene;

const sc_core::sc_time kMemPeriod(7.5, sc_core::SC_NS);

uwme::rtl::TextureUnitConfig config_for(const Scene& s, const TextureUnitParams& p) {
  uwme::rtl::TextureUnitConfig c;
  c.texture = p;
  c.width = s.cur.cols;
  c.height = s.cur.rows;
  return c;
}

struct Case {
  std::string name;
  Scene scene;
  uwme::rtl::TextureUnitConfig cfg;
  int gap = 0;
  bool backpressure = false;
  std::vector<uwme::TextureUnitFrame> expected;
  std::unique_ptr<TextureBench> bench;
  bool hidden = true;  // every fetch after a frame's first behind the compute (false: a stall expected)
};

// eq. 6.11's words of one patch: per row of the clamped rectangle, from the word of its
// first column to the word of its last (base + y·W + x, 4 pixels a word).
std::uint64_t eq611_words(cv::Point p, const uwme::rtl::TextureUnitConfig& c, std::uint32_t base, int half) {
  const int y0 = std::max(0, p.y - half), y1 = std::min(c.height - 1, p.y + half);
  const int x0 = std::max(0, p.x - half), x1 = std::min(c.width - 1, p.x + half);
  std::uint64_t words = 0;
  for (int y = y0; y <= y1; ++y) {
    const std::uint64_t row = base + static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(c.width);
    words += ((row + static_cast<std::uint64_t>(x1)) >> 2) - ((row + static_cast<std::uint64_t>(x0)) >> 2) + 1;
  }
  return words;
}

// Every result against the reference model: in order, one per pair, the empty frame's
// one marker, the frame's threshold with each.
void check_values(const Case& k) {
  SCOPED_TRACE(k.name);
  const auto& got = k.bench->results;
  std::size_t i = 0;
  for (std::size_t f = 0; f < k.expected.size(); ++f) {
    const uwme::TextureUnitFrame& ex = k.expected[f];
    if (ex.pairs.empty()) {
      ASSERT_LT(i, got.size());
      EXPECT_TRUE(got[i].empty) << "frame " << f;
      EXPECT_TRUE(got[i].last);
      EXPECT_EQ(got[i].threshold, INT32_MIN);
      ++i;
      continue;
    }
    for (std::size_t j = 0; j < ex.pairs.size(); ++j, ++i) {
      ASSERT_LT(i, got.size());
      const auto& e = ex.pairs[j];
      const auto& r = got[i];
      EXPECT_EQ(r.similarity, e.similarity) << "frame " << f << " pair " << j;
      EXPECT_EQ(r.kept, e.kept) << "frame " << f << " pair " << j;
      EXPECT_EQ(r.outside, e.outside) << "frame " << f << " pair " << j;
      EXPECT_EQ(r.zero_variance, e.zero_variance) << "frame " << f << " pair " << j;
      EXPECT_EQ(r.threshold, ex.threshold) << "frame " << f << " pair " << j;
      EXPECT_EQ(r.last, j + 1 == ex.pairs.size()) << "frame " << f << " pair " << j;
      EXPECT_FALSE(r.empty);
    }
  }
  EXPECT_EQ(i, got.size());
  EXPECT_EQ(k.bench->dut.frames(), k.expected.size());
}

// The clocks: compute = Σ texture_frame_cycles; the words = both patches of every pair in
// the set (texture_patch_words, or eq. 6.11's count at a width that is no multiple of 4).
void check_clocks(const Case& k) {
  SCOPED_TRACE(k.name);
  const TextureBench& b = *k.bench;
  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(k.cfg.texture);
  std::uint64_t cycles = 0, words_cur = 0, words_ref = 0, closed_words = 0;
  for (std::size_t f = 0; f < k.expected.size(); ++f) {
    const uwme::TextureUnitFrame& ex = k.expected[f];
    cycles += static_cast<std::uint64_t>(
        uwme::texture_frame_cycles(g, static_cast<int>(ex.pairs.size()), ex.in_set));
    for (std::size_t j = 0; j < ex.pairs.size(); ++j) {
      if (ex.pairs[j].outside) continue;
      const TextureUnitInput& in = k.scene.frames[f][j];
      words_cur += eq611_words({in.cx, in.cy}, k.cfg, k.cfg.cur_base, g.patch_half);
      words_ref += eq611_words({in.rx, in.ry}, k.cfg, k.cfg.ref_base, g.patch_half);
      closed_words += static_cast<std::uint64_t>(
          uwme::texture_patch_words({in.cx, in.cy}, k.cfg.width, k.cfg.height, g.patch_half) +
          uwme::texture_patch_words({in.rx, in.ry}, k.cfg.width, k.cfg.height, g.patch_half));
    }
  }
  EXPECT_EQ(b.dut.compute_cycles(), cycles);
  EXPECT_EQ(b.dut.fetch_words(), words_cur + words_ref);
  EXPECT_EQ(b.cur_mem.read_words(), words_cur);
  EXPECT_EQ(b.ref_mem.read_words(), words_ref);
  const bool aligned = k.cfg.width % 4 == 0 && k.cfg.cur_base % 4 == 0 && k.cfg.ref_base % 4 == 0;
  if (aligned) EXPECT_EQ(b.dut.fetch_words(), closed_words) << "texture_patch_words";
  else EXPECT_NE(b.dut.fetch_words(), closed_words) << "eq. 6.11 words differ from the closed form here";
  EXPECT_EQ(b.cur_mem.write_words() + b.ref_mem.write_words(), 0u);
  std::printf("[%s] stage %llu clocks: compute %llu, stall %llu (fetch wait %llu, first fetches %llu); fetch engine "
              "%llu clocks, %llu words in %llu requests, %llu activations\n",
              k.name.c_str(), static_cast<unsigned long long>(b.dut.stage_cycles()),
              static_cast<unsigned long long>(b.dut.compute_cycles()),
              static_cast<unsigned long long>(b.dut.stall_cycles()),
              static_cast<unsigned long long>(b.dut.fetch_wait_cycles()),
              static_cast<unsigned long long>(b.dut.first_fetch_cycles()),
              static_cast<unsigned long long>(b.dut.fetch_cycles()),
              static_cast<unsigned long long>(b.dut.fetch_words()), static_cast<unsigned long long>(b.dut.requests()),
              static_cast<unsigned long long>(b.dut.activations()));
}

// Every clock of a frame's stage is a compute clock, a wait of the compute engine (for a
// patch, a pair or out_ready_i) or the empty frame's output marker; with the feeder
// always presenting its next item the frames' stages follow one another without a gap.
void check_time_line(const Case& k) {
  SCOPED_TRACE(k.name);
  const TextureBench& b = *k.bench;
  ASSERT_FALSE(b.in_edges.empty());
  ASSERT_FALSE(b.results.empty());
  const auto& fc = b.dut.frame_clocks();
  ASSERT_EQ(fc.size(), k.expected.size());
  std::uint64_t stage = 0, empty_out = 0;
  for (std::size_t f = 0; f < fc.size(); ++f) {
    const uwme::rtl::TextureFrameClocks& c = fc[f];
    EXPECT_EQ(c.stage, c.compute + c.fetch_wait + c.input_wait + c.output_stall + (c.empty ? 1u : 0u)) << f;
    stage += c.stage;
    empty_out += c.empty;
  }
  EXPECT_EQ(b.dut.stage_cycles(), stage);
  EXPECT_EQ(b.dut.stall_cycles(),
            b.dut.fetch_wait_cycles() + b.dut.input_wait_cycles() + b.dut.output_stall_cycles());
  EXPECT_EQ(b.dut.stage_cycles(), b.dut.compute_cycles() + b.dut.stall_cycles() + empty_out);
  if (k.gap == 0) {
    EXPECT_EQ(b.results.back().edge - b.in_edges.front() + 1, stage);
  }
}

// The first patch's fetch as measured (from the clock after its pair's transfer to its
// last word) less texture_first_fetch_cycles of its words, for a whole patch at the
// default geometry on a 420-pixel-wide image: the spread docs/texture_unit.md gives
// (the SDRAM rows the patch crosses, the rows left open, a refresh on the way). A patch
// clamped at the border crosses fewer rows: below the closed form, never below its words
// + the CAS latency.
constexpr std::int64_t kFirstFetchSpreadLo = -6, kFirstFetchSpreadHi = 15;

// The stage against the closed form (texture_stage_clocks): exact but for the first
// patch's fetch, which is measured, and the results' back-pressure; every later fetch
// hidden (no wait for a patch beyond the first).
void check_stage(const Case& k) {
  SCOPED_TRACE(k.name);
  const TextureBench& b = *k.bench;
  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(k.cfg.texture);
  const auto& fc = b.dut.frame_clocks();
  ASSERT_EQ(fc.size(), k.expected.size());
  const bool aligned = k.cfg.width % 4 == 0 && k.cfg.cur_base % 4 == 0;
  for (std::size_t f = 0; f < fc.size(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const uwme::TextureStageClocks closed =
        uwme::texture_stage_clocks(g, k.scene.frames[f], k.expected[f], k.cfg.width, k.cfg.height);
    const uwme::rtl::TextureFrameClocks& c = fc[f];
    EXPECT_EQ(c.compute, static_cast<std::uint64_t>(closed.compute));
    EXPECT_EQ(c.input_wait, static_cast<std::uint64_t>(closed.other - (c.empty ? 1 : 0)));
    if (k.hidden) {
      EXPECT_EQ(c.stage - c.first_fetch - c.output_stall, static_cast<std::uint64_t>(closed.compute + closed.other));
      EXPECT_EQ(c.fetch_wait, c.first_fetch) << "a fetch after the first not hidden";
    } else {  // the stall shows, and is the whole difference from the closed form
      EXPECT_EQ(c.stage - c.fetch_wait - c.output_stall, static_cast<std::uint64_t>(closed.compute + closed.other));
      if (closed.first_fetch > 0 && k.expected[f].in_set > 1) {
        EXPECT_GT(c.fetch_wait, c.first_fetch);
      }
    }
    if (!k.backpressure) {
      EXPECT_EQ(c.output_stall, 0u);
    }
    EXPECT_EQ(c.first_fetch > 0, closed.first_fetch > 0);
    if (closed.first_fetch == 0) continue;
    const std::size_t first = static_cast<std::size_t>(closed.other - 1);  // the first pair of the set
    ASSERT_FALSE(k.expected[f].pairs[first].outside);
    const TextureUnitInput& in = k.scene.frames[f][first];
    EXPECT_EQ(c.first_fetch_words, eq611_words({in.cx, in.cy}, k.cfg, k.cfg.cur_base, g.patch_half));
    const auto measured = static_cast<std::int64_t>(c.first_fetch);
    const std::int64_t closed_fetch =
        aligned ? closed.first_fetch : uwme::texture_first_fetch_cycles(static_cast<std::int64_t>(c.first_fetch_words));
    const int hp = g.patch_half;
    const bool whole = in.cx >= hp && in.cy >= hp && in.cx + hp < k.cfg.width && in.cy + hp < k.cfg.height;
    if (g.patch_half == uwme::texture_unit_geometry(TextureUnitParams{}).patch_half && k.cfg.width == 420) {
      if (whole) {
        EXPECT_GE(measured - closed_fetch, kFirstFetchSpreadLo);
      }
      EXPECT_LE(measured - closed_fetch, kFirstFetchSpreadHi);
      // The constant's case: a whole patch, the unit's first fetch on idle memories.
      if (whole && f == 0) {
        EXPECT_EQ(measured, closed_fetch) << "kTextureFirstFetchOverheadCycles";
      }
    }
    EXPECT_GE(measured, static_cast<std::int64_t>(c.first_fetch_words) + uwme::rtl::SdramParams{}.cas_latency);
    std::printf("[%s] frame %zu: stage %llu = compute %lld + other %lld + first fetch %llu (%llu words, overhead %lld; "
                "closed form %lld)%s\n",
                k.name.c_str(), f, static_cast<unsigned long long>(c.stage), static_cast<long long>(closed.compute),
                static_cast<long long>(closed.other), static_cast<unsigned long long>(c.first_fetch),
                static_cast<unsigned long long>(c.first_fetch_words),
                static_cast<long long>(measured) - static_cast<long long>(c.first_fetch_words),
                static_cast<long long>(closed_fetch), c.output_stall ? " + results' back-pressure" : "");
  }
}

// The datapath's registers within their widths (texture_unit_geometry), and its largest
// energy the largest the reference gives for the patches it computed.
void check_register_widths(const Case& k) {
  SCOPED_TRACE(k.name);
  const uwme::TextureUnitGeometry g = uwme::texture_unit_geometry(k.cfg.texture);
  const uwme::rtl::TextureDatapathPeaks& pk = k.bench->dut.datapath_peaks();
  using uwme::widths::bits_for;
  EXPECT_GT(pk.f_abs, 0u);
  EXPECT_LE(pk.f_abs, g.f_max);
  EXPECT_LE(bits_for(pk.f_abs) + 1, g.f_bits);  // signed F
  EXPECT_GT(pk.energy, 0u);
  EXPECT_LE(pk.energy, g.energy_max);
  EXPECT_LE(bits_for(pk.energy), g.energy_bits);
  EXPECT_GT(pk.variance, 0u);
  EXPECT_LE(bits_for(pk.variance), g.variance_bits);
  EXPECT_GT(pk.root, 0u);
  EXPECT_LE(bits_for(pk.root), g.root_bits);
  EXPECT_LE(pk.root * pk.root, pk.variance);
  std::uint64_t energy = 0;
  for (std::size_t f = 0; f < k.expected.size(); ++f)
    for (std::size_t j = 0; j < k.expected[f].pairs.size(); ++j) {
      if (k.expected[f].pairs[j].outside) continue;
      const TextureUnitInput& in = k.scene.frames[f][j];
      for (const std::uint64_t e : uwme::texture_energies_at(k.scene.cur, {in.cx, in.cy}, k.cfg.texture))
        energy = std::max(energy, e);
      for (const std::uint64_t e : uwme::texture_energies_at(k.scene.ref, {in.rx, in.ry}, k.cfg.texture))
        energy = std::max(energy, e);
    }
  EXPECT_EQ(pk.energy, energy);
  std::printf("[%s] peaks |F| %llu (%d of %d bits), energy %llu (%d of %d), Da/Db %llu (%d of %d), root %llu (%d of %d)\n",
              k.name.c_str(), static_cast<unsigned long long>(pk.f_abs), bits_for(pk.f_abs) + 1, g.f_bits,
              static_cast<unsigned long long>(pk.energy), bits_for(pk.energy), g.energy_bits,
              static_cast<unsigned long long>(pk.variance), bits_for(pk.variance), g.variance_bits,
              static_cast<unsigned long long>(pk.root), bits_for(pk.root), g.root_bits);
}

TEST(TextureUnitRtl, RefusesAConfigurationAbove64Bits) {
  uwme::rtl::TextureUnitConfig c;
  c.texture.energy_window = 41;  // m = 25, s = 2, L5S5: 65-bit variances
  ASSERT_FALSE(uwme::texture_unit_geometry(c.texture).fits_64_bits);
  try {
    uwme::rtl::TextureUnit refused("refused", c);
    ADD_FAILURE() << "constructed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("64 bits"), std::string::npos) << e.what();
  }
  c.texture.mask = uwme::TextureMask::L3L3;
  c.texture.energy_window = 79;  // L3L3's first w above 64 bits
  EXPECT_THROW(uwme::rtl::TextureUnit("refused_l3", c), std::invalid_argument);
  c.texture.energy_window = 8;  // even: the reference model's own check
  EXPECT_THROW(uwme::rtl::TextureUnit("even", c), std::invalid_argument);
}

TEST(TextureUnitRtl, MatchesTheReferenceModelBitForBit) {
  std::vector<Case> cases;
  const Scene a = aero_scene(420, 288, 11);
  if (a.cur.empty()) GTEST_SKIP() << "opencv-doc's aero1.jpg not found in " << UWME_OPENCV_SAMPLES_DIR;
  const TextureUnitParams def;
  cases.push_back({"aero", a, config_for(a, def), 0, true, {}, nullptr});
  cases.push_back({"gaps", a, config_for(a, def), 300, false, {}, nullptr});
  cases.push_back({"awake", a, config_for(a, def), 300, false, {}, nullptr});
  cases.back().cfg.sleep_when_idle = false;
  // The largest energy windows whose widths fit 64 bits with the default m and s (w + 2
  // does not: refused above), L5S5 and L3L3 (the weakest mask, the widest window).
  TextureUnitParams big;
  big.energy_window = 39;
  const Scene s = bounds_scene(true);
  cases.push_back({"bounds", s, config_for(s, big), 0, true, {}, nullptr});
  TextureUnitParams big3;
  big3.mask = uwme::TextureMask::L3L3;
  big3.energy_window = 77;
  const Scene s3 = bounds_scene(false);
  cases.push_back({"bounds_l3", s3, config_for(s3, big3), 0, false, {}, nullptr});
  const Scene o = aero_scene(210, 144, 5);
  cases.push_back({"odd", o, config_for(o, def), 0, false, {}, nullptr});
  cases.back().cfg.cur_base = 1000003;
  cases.back().cfg.ref_base = 2000001;
  cases.back().cfg.max_burst = 3;
  // The other statistics and masks (StdDev: Li's root in the energy stage), real bounds.
  TextureUnitParams sd;
  sd.statistic = uwme::TextureStatistic::StdDev;
  sd.mask = uwme::TextureMask::E5S5;
  sd.window_margin = 2.5;
  cases.push_back({"stddev", a, config_for(a, sd), 0, false, {}, nullptr});
  TextureUnitParams pos;
  pos.statistic = uwme::TextureStatistic::PosMean;
  pos.mask = uwme::TextureMask::E5L5;
  cases.push_back({"posmean", a, config_for(a, pos), 0, false, {}, nullptr});
  TextureUnitParams neg;
  neg.statistic = uwme::TextureStatistic::NegMean;
  neg.mask = uwme::TextureMask::E3E3;
  neg.subsample = 0;  // the nine-points mode
  cases.push_back({"negmean", a, config_for(a, neg), 0, false, {}, nullptr});
  // The first fetch at the default: one pair a frame, its current point's patch whole
  // (35×35) anywhere inside the image, the memories as the frames before left them.
  Scene sweep = a;
  sweep.frames.clear();
  {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> ux(17, 420 - 18), uy(17, 288 - 18);
    const cv::Mat m = uwme::test::warp_matrix(a.cur);
    for (int i = 0; i < 48; ++i) {
      const cv::Point c(ux(rng), uy(rng)), r = uwme::test::map_point(m, c, a.cur.size());
      sweep.frames.push_back({{c.x, c.y, r.x, r.y, {210, 144}}});
    }
  }
  cases.push_back({"sweep", sweep, config_for(sweep, def), 0, false, {}, nullptr});
  // A small window (m = 3, w = 3: a 9×9 patch, 28 compute clocks, ≈ 30 words): the fetch
  // is not hidden, and the unit says so (fetch_wait_cycles() beyond the first fetches).
  TextureUnitParams small;
  small.neighbourhood = 3;
  small.energy_window = 3;
  small.subsample = 1;
  cases.push_back({"small", a, config_for(a, small), 0, false, {}, nullptr});
  cases.back().hidden = false;

  // The patterns drive the energies to their largest: L3L3 to the width's bound, L5S5 to
  // half of it (texture_unit_geometry's f_max, gain · 255, needs negative pixels there).
  const uwme::TextureUnitGeometry gb = uwme::texture_unit_geometry(big), gb3 = uwme::texture_unit_geometry(big3);
  ASSERT_TRUE(gb.fits_64_bits && gb3.fits_64_bits);
  ASSERT_EQ(gb.variance_bits, 64);
  ASSERT_EQ(gb3.variance_bits, 64);
  for (const std::uint64_t e : uwme::texture_energies_at(s.cur, {100, 60}, big)) ASSERT_EQ(e, gb.energy_max / 2);
  for (const std::uint64_t e : uwme::texture_energies_at(s3.cur, {100, 60}, big3)) ASSERT_EQ(e, gb3.energy_max);

  sc_core::sc_clock mem("mem", kMemPeriod);
  for (Case& k : cases) {
    for (const auto& f : k.scene.frames)
      k.expected.push_back(uwme::run_texture_unit(k.scene.cur, k.scene.ref, f, k.cfg.texture));
    k.bench = std::make_unique<TextureBench>(("bench_" + k.name).c_str(), k.cfg, kMemPeriod);
    k.bench->clk_i(mem);
    k.bench->cur_mem.load_image(k.cfg.cur_base, k.scene.cur);
    k.bench->ref_mem.load_image(k.cfg.ref_base, k.scene.ref);
    k.bench->items = uwme::test::texture_items(k.scene.frames, k.gap);
    k.bench->backpressure = k.backpressure;
  }
  auto all_done = [&] {
    for (const Case& k : cases)
      if (!k.bench->finished()) return false;
    return true;
  };
  const sc_core::sc_time limit(100, sc_core::SC_MS);
  while (!all_done() && sc_core::sc_time_stamp() < limit) sc_core::sc_start(sc_core::sc_time(0.2, sc_core::SC_MS));
  ASSERT_TRUE(all_done());

  for (const Case& k : cases) {
    check_values(k);
    check_clocks(k);
    check_register_widths(k);
    check_time_line(k);
    check_stage(k);
  }
  // At the bounds the registers reach their widths (bounds_l3, a 0/255 pattern): L3L3's
  // |F| and energies their largest; Da/Db within 6 bits of their 64 (the width's bound,
  // n·Σa², is above Da's largest, n·Σa² − (Σa)²; 58 bits here) and the roots within 3.
  {
    const uwme::rtl::TextureDatapathPeaks& pk = cases[4].bench->dut.datapath_peaks();
    EXPECT_EQ(pk.f_abs, gb3.f_max);
    EXPECT_EQ(pk.energy, gb3.energy_max);
    EXPECT_GE(uwme::widths::bits_for(pk.variance), gb3.variance_bits - 6);
    EXPECT_GE(uwme::widths::bits_for(pk.root), gb3.root_bits - 3);
  }
  // The small window's stall, reported.
  {
    const TextureBench& sm = *cases[cases.size() - 1].bench;
    EXPECT_GT(sm.dut.fetch_wait_cycles(), sm.dut.first_fetch_cycles()) << "the stall of a fetch not hidden";
    std::printf("[small] fetch wait %llu clocks, %llu of them first fetches\n",
                static_cast<unsigned long long>(sm.dut.fetch_wait_cycles()),
                static_cast<unsigned long long>(sm.dut.first_fetch_cycles()));
  }
  // What the stimuli cover.
  int zero = 0, outside = 0, kept = 0, rejected = 0;
  for (const auto& r : cases[0].bench->results) {
    zero += r.zero_variance;
    outside += r.outside;
    kept += r.kept;
    rejected += !r.kept && !r.outside && !r.empty;
  }
  EXPECT_GE(zero, 2);
  EXPECT_GE(outside, 5);
  EXPECT_GT(kept, 10);
  EXPECT_GT(rejected, 3);
  EXPECT_GT(cases[0].bench->dut.output_stall_cycles(), 0u) << "back-pressure seen";
  for (const int b : {3, 4}) {
    const auto& bounds = cases[static_cast<std::size_t>(b)].expected[0].pairs;
    EXPECT_TRUE(bounds[0].zero_variance) << cases[static_cast<std::size_t>(b)].name;
    EXPECT_EQ(bounds[1].similarity, uwme::kTextureSimilarityOne) << cases[static_cast<std::size_t>(b)].name;
    EXPECT_LT(bounds[2].similarity, -uwme::kTextureSimilarityOne / 2) << cases[static_cast<std::size_t>(b)].name;
  }

  // Sleeping moves no clock: the same transfers at the same edges as clocked on every edge.
  const TextureBench& sleeping = *cases[1].bench;
  const TextureBench& awake = *cases[2].bench;
  EXPECT_EQ(sleeping.in_edges, awake.in_edges);
  ASSERT_EQ(sleeping.results.size(), awake.results.size());
  for (std::size_t i = 0; i < awake.results.size(); ++i) EXPECT_EQ(sleeping.results[i].edge, awake.results[i].edge) << i;
  EXPECT_EQ(sleeping.dut.stall_cycles(), awake.dut.stall_cycles());
  EXPECT_EQ(sleeping.dut.compute_cycles(), awake.dut.compute_cycles());
  EXPECT_LT(sleeping.dut.activations() + 1000, awake.dut.activations());
}

}  // namespace
