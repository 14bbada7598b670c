// The board controller's loosely-timed view (systemc_modules/board_controller/
// board_controller_lt.h) between stand-ins of its neighbours and the real PCI DMA LT:
// the DMA jobs go in the RTL's order (prediction, reference down after the host's
// command; pair records, image up after the frame's last result), each starting on a
// PCI clock edge and lasting the closed form of the RTL's bursts (timing::pci_block_clocks,
// the image's first word timing::image_up_wait_clocks late); the pair records are
// pair_record.h's, the host-memory addresses board_protocol.h's; the frame memory goes
// back to the grabber after the image; a field the grabber could not store is reported
// dropped with board_protocol's reason and sends nothing up.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "reference_model/timing.h"
#include "systemc_modules/address_generator/address_generator_lt.h"
#include "systemc_modules/board_controller/board_controller_lt.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "systemc_modules/pci/pci_dma_lt.h"
#include "tests/systemc/lt_rig.h"

namespace {

using namespace uwme::tlmv;
namespace board = uwme::board;
constexpr int kW = 32, kH = 8;

struct Job {
  tlm::tlm_command cmd;
  std::uint64_t addr;
  std::size_t bytes;
  sc_core::sc_time start, end;
};

// Between the board and the PCI DMA: every job as it goes by.
struct DmaProbe : sc_core::sc_module {
  tlm_utils::simple_target_socket<DmaProbe> board_side{"board_side"};
  tlm_utils::simple_initiator_socket<DmaProbe> pci_side{"pci_side"};
  std::vector<Job> jobs;
  explicit DmaProbe(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    board_side.register_b_transport(this, &DmaProbe::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
    const sc_core::sc_time start = sc_core::sc_time_stamp() + delay;
    pci_side->b_transport(trans, delay);
    jobs.push_back({trans.get_command(), trans.get_address(), trans.get_data_length(), start,
                    sc_core::sc_time_stamp() + delay});
  }
};

using Initiator = BoardControllerLt::Initiator;

struct Bench : sc_core::sc_module {
  BoardControllerLtParams params;
  BoardControllerLt board;
  uwme::rtl::PciParams pci_params;
  PciDmaLt pci;
  DmaProbe probe{"probe"};
  SdramLt m0, m1, ref;
  test::Initiator grabber{"grabber"}, detector{"detector"};
  test::WriteSink grabber_control{"grabber_control"}, ag_control{"ag_control"};
  test::Recorder<MatchFrameLt> matcher{"matcher"};
  sc_core::sc_signal<bool> cmd_toggle{"cmd_toggle"}, cmd_has_ref{"cmd_has_ref"}, cmd_keep_ref{"cmd_keep_ref"}, done_dropped{"done_dropped"};
  sc_core::sc_signal<std::uint32_t> done_frames{"done_frames"}, done_pairs{"done_pairs"};
  std::vector<std::uint32_t> done_seen;  // done_pairs at each done_frames change, dropped as ~0

  SC_HAS_PROCESS(Bench);
  explicit Bench(const sc_core::sc_module_name& name)
      : sc_core::sc_module(name),
        board("board", make_params()),
        pci("pci", make_pci()),
        m0("m0", uwme::rtl::SdramParams{}, kW * kH),
        m1("m1", uwme::rtl::SdramParams{}, kW * kH),
        ref("ref", uwme::rtl::SdramParams{}, kW * kH) {
    // The host's side, the stand-ins' sockets, the DMA through the probe, the memories.
    board.cmd_toggle_i(cmd_toggle);
    grabber.socket.bind(board.field_status);
    board.cmd_has_ref_i(cmd_has_ref);
    board.cmd_keep_ref_i(cmd_keep_ref);
    detector.socket.bind(board.corner_list);
    board.done_frames_o(done_frames);
    board.grabber_control.bind(grabber_control.socket);
    board.done_dropped_o(done_dropped);
    board.ag_control.bind(ag_control.socket);
    board.done_pairs_o(done_pairs);
    board.match.bind(matcher.socket);
    board.dma.bind(probe.board_side);
    probe.pci_side.bind(pci.socket);
    SdramLt* memories[] = {&m0, &m1, &ref};
    Initiator* masters[] = {&board.up_mem0, &board.up_mem1, &board.ld_mem};
    for (int i = 0; i < 3; ++i) masters[i]->bind(memories[i]->socket);
    matcher.answer = [](MatchFrameLt& f) {  // point i matched to (x + i, y), kept if i is even
      for (std::size_t i = 0; i < f.corners->size(); ++i) {
        uwme::MatchResult r;
        r.cx = (*f.corners)[i].x;
        r.cy = (*f.corners)[i].y;
        r.rx = r.cx + static_cast<int>(i);
        r.ry = r.cy;
        r.score = 1000 - static_cast<std::int32_t>(i);
        r.found = true;
        r.kept = i % 2 == 0;
        f.results.push_back(r);
      }
      f.first_start = sc_core::sc_time_stamp();
      sc_core::wait(10, sc_core::SC_US);  // the matcher at work
    };
    SC_THREAD(run);
    SC_METHOD(on_done);
    sensitive << done_frames;
    dont_initialize();
  }
  BoardControllerLtParams make_params() {
    params.width = kW;
    params.height = kH;
    params.max_points = 8;
    return params;
  }
  uwme::rtl::PciParams make_pci() {
    pci_params.host_bytes = board::HostMemoryMap(kW, kH, 8).total;
    return pci_params;
  }
  void field(int image, bool stored, bool complete) {
    FieldLt f;
    f.image = image;
    f.memory = image % 2;
    f.stored = stored;
    f.complete = complete;
    f.last_pixel = sc_core::sc_time_stamp();
    sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
    send(grabber.socket, f, zero);
  }
  void corner_list(int image) {
    CornerListLt list;
    list.image = image;
    list.last_pixel = sc_core::sc_time_stamp();
    list.corners = {{10, 3, 900}, {12, 4, 800}, {20, 5, 700}};
    list.end_of_field_cycles = 13;
    sc_core::sc_time zero = sc_core::SC_ZERO_TIME;
    send(detector.socket, list, zero);
  }
  void command(bool has_ref) {
    cmd_has_ref.write(has_ref);
    cmd_toggle.write(!cmd_toggle.read());
  }
  void run() {
    const board::HostMemoryMap map(kW, kH, 8);
    const auto prediction = board::encode_prediction(uwme::FixedHomography::from_double({1, 0, 3, 0, 1, 0, 0, 0, 1}));
    std::copy(prediction.begin(), prediction.end(), pci.host().begin() + map.prediction);
    for (int i = 0; i < kW * kH; ++i) pci.host()[map.reference + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
    for (int i = 0; i < kW * kH; ++i) m0.data()[i] = static_cast<std::uint8_t>(255 - i % 256);
    command(true);  // frame 0's reference
    wait(1, sc_core::SC_US);
    field(0, true, false);
    wait(2, sc_core::SC_US);
    field(0, true, true);
    corner_list(0);
    wait(1, sc_core::SC_MS);
    command(false);  // frame 1: no reference; its field could not be stored
    field(1, false, false);
    wait(2, sc_core::SC_US);
    field(1, false, true);
    corner_list(1);
    wait(1, sc_core::SC_MS);
  }
  void on_done() { done_seen.push_back(done_dropped.read() ? ~0u : done_pairs.read()); }
};

TEST(BoardControllerLt, JobsInTheRtlsOrderPairRecordsReleaseAndDrop) {
  Bench b("bench");
  sc_core::sc_start();
  const board::HostMemoryMap map(kW, kH, 8);
  const sc_core::sc_time t_pci = period_of(b.pci_params.clock_hz);
  const double bpc = static_cast<double>(b.pci_params.bytes_per_clock);
  auto clocks = [&](std::size_t bytes) {
    return std::llround(uwme::timing::pci_block_clocks(static_cast<std::int64_t>(bytes), bpc, b.pci_params.burst_bytes));
  };
  // Prediction and reference down, then pair records and image up; nothing for frame 1.
  const std::size_t pair_bytes = board::pair_list_bytes(2);  // points 0 and 2 kept
  const Job expected[] = {{tlm::TLM_READ_COMMAND, map.prediction, board::kPredictionBytes, {}, {}},
                          {tlm::TLM_READ_COMMAND, map.reference, map.frame_bytes, {}, {}},
                          {tlm::TLM_WRITE_COMMAND, map.pairs, pair_bytes, {}, {}},
                          {tlm::TLM_WRITE_COMMAND, map.image, map.frame_bytes, {}, {}}};
  ASSERT_EQ(b.probe.jobs.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const Job& j = b.probe.jobs[i];
    EXPECT_EQ(j.cmd, expected[i].cmd) << i;
    EXPECT_EQ(j.addr, expected[i].addr) << i;
    EXPECT_EQ(j.bytes, expected[i].bytes) << i;
    const double edge = j.start / t_pci;
    EXPECT_NEAR(edge, std::round(edge), 1e-6) << "job " << i << " starts on a PCI clock edge";
    EXPECT_EQ(j.end - j.start, t_pci * static_cast<double>(clocks(j.bytes))) << i;
    if (i > 0) {
      EXPECT_GE(j.start, b.probe.jobs[i - 1].end) << "one job at a time";
    }
  }
  // The reference is in the reference memory, the prediction in the address generator's
  // registers with the frame memory selected, before the list went to the matcher.
  EXPECT_EQ(b.ref.data()[5], 5);
  ASSERT_EQ(b.ag_control.writes.size(), 2u);
  EXPECT_EQ(b.ag_control.writes[0].addr, AddressGeneratorLt::kSelectAddr);
  EXPECT_EQ(board::load_word(b.ag_control.writes[0].bytes.data()), 0u);
  EXPECT_EQ(b.ag_control.writes[1].addr, AddressGeneratorLt::kPredictionAddr);
  EXPECT_EQ(board::decode_prediction(b.ag_control.writes[1].bytes.data()).q[2], std::int64_t{3} << 24);
  ASSERT_EQ(b.matcher.got.size(), 1u);  // frame 1 is not matched
  // The list is matched once ready: 13 pixel clocks after the last pixel, and after the reference.
  EXPECT_GE(b.matcher.at[0], sc_core::sc_time(3, sc_core::SC_US) + period_of(b.params.pixel_hz) * 13.0);
  EXPECT_GE(b.matcher.at[0], b.probe.jobs[1].end);
  EXPECT_LE(b.probe.jobs[2].start - b.matcher.at[0], sc_core::sc_time(10, sc_core::SC_US) + t_pci);
  // The pair records in host RAM (pair_record.h).
  EXPECT_EQ(board::load_word(&b.pci.host()[map.pairs]), 2u);
  for (std::uint32_t n = 0; n < 2; ++n) {
    uwme::rtl::PairRecord rec;
    for (std::size_t w = 0; w < rec.w.size(); ++w) rec.w[w] = board::load_word(&b.pci.host()[map.pair_record(n) + 4 * w]);
    const int i = static_cast<int>(2 * n);
    EXPECT_EQ(rec.point(), i);
    EXPECT_EQ(rec.rx(), rec.cx() + i);
    EXPECT_EQ(rec.score(), 1000 - i);
  }
  EXPECT_EQ(b.pci.host()[map.image + 7], 255 - 7);
  // The image's memory back to the grabber; frame 1's was never taken.
  ASSERT_EQ(b.grabber_control.writes.size(), 1u);
  EXPECT_EQ(b.grabber_control.writes[0].addr, 0u);
  // Frame 0 done with its 2 pairs, frame 1 dropped.
  EXPECT_EQ(b.done_seen, (std::vector<std::uint32_t>{2u, ~0u}));
  const auto& mon = b.board.monitors();
  EXPECT_TRUE(mon.at(1).dropped);
  EXPECT_EQ(mon.at(1).drop_reason, board::drop_reason_text(board::DropReason::frame_memory_busy));
  EXPECT_EQ(mon.at(0).pairs, 2u);
  const std::int64_t wait_clocks = uwme::timing::image_up_wait_clocks(bpc);
  EXPECT_EQ(mon.at(0).pci_clocks, static_cast<std::uint64_t>(clocks(board::kPredictionBytes) + clocks(map.frame_bytes) +
                                                              clocks(pair_bytes) + clocks(map.frame_bytes) + wait_clocks));
}

}  // namespace
