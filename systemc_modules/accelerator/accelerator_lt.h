#pragma once
// The accelerator board (thesis fig. 6.1), loosely-timed TLM-2.0 view: the same blocks
// and the same host interface as the RTL view (accelerator.h), with the work of each
// block computed by the reference model's kernels and its time annotated from the RTL's
// cycle behaviour (docs/tlm.md).
//
//   video (target socket) — one transaction per active line from the camera (testbench/
//       video_source_lt.h), with the line's time as annotated delay: the frame grabber
//       writes it into frame memory k mod 2 (b_transport to that SdramLt); at a field's
//       first line a frame memory still held by frame k − 2 drops the field (the board
//       is behind), as in the RTL.
//   corner detector — at the field's last line, on the frame memory through DMI
//       (CornerDetectorLt); the list is ready its end-of-field cycles later.
//   matcher — once the list is ready and the host's reference for the frame is in the
//       reference memory (or the host said "none"): MatcherLt on both memories through
//       DMI; its fetch and match cycles advance the matcher's local time (a quantum
//       keeper per point: temporal decoupling, synchronised at the quantum).
//   PCI — one DMA job at a time, in the order they were asked for (the RTL's job queue):
//       prediction + reference down after a host command, pair records + current image up
//       after a frame's last result; each a b_transport to PciDmaLt, whose annotated
//       time the PCI thread waits. After the image, done_frames_o counts the frame.
// Host registers (cmd_toggle_i, cmd_has_ref_i) and status registers (done_*) are the
// RTL's signals, so testbench/host_driver.h drives both views unchanged; per-frame
// timing goes into rtl::FrameMonitor as in the RTL.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "systemc_modules/accelerator/accelerator.h"
#include "systemc_modules/board_controller/board_controller.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/corner_detector/corner_detector_lt.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "systemc_modules/matcher/matcher_lt.h"
#include "systemc_modules/pci/pci_dma_lt.h"

namespace uwme::tlmv {

// Carried by every video line transaction (the camera's timing of the line).
struct VideoLineExtension : tlm::tlm_extension<VideoLineExtension> {
  int image = 0;            // index of the image in the stream
  int row = 0;              // active row, 0 .. H − 1
  bool last_row = false;
  sc_core::sc_time vsync;   // when the field's vsync was sampled

  tlm::tlm_extension_base* clone() const override { return new VideoLineExtension(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override {
    *this = static_cast<const VideoLineExtension&>(other);
  }
};

struct AcceleratorLtConfig {
  rtl::AcceleratorConfig board;    // the RTL view's configuration (same keys)
  double pixel_hz = 8.0e6, compute_hz = 15.0e6;
  sc_core::sc_time quantum = sc_core::sc_time(10, sc_core::SC_US);  // temporal decoupling
};

class AcceleratorLt : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<AcceleratorLt> video{"video"};
  sc_core::sc_in<bool> cmd_toggle_i{"cmd_toggle_i"}, cmd_has_ref_i{"cmd_has_ref_i"};
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};
  sc_core::sc_out<std::uint32_t> done_pairs_o{"done_pairs_o"};

  UWME_SC_HAS_PROCESS(AcceleratorLt);
  AcceleratorLt(const sc_core::sc_module_name& name, const AcceleratorLtConfig& config);

  SdramLt frame_memory0, frame_memory1, reference_memory;
  PciDmaLt pci;
  CornerDetectorLt corner_detector;
  MatcherLt matcher;

  // The host RAM layout, the same as the RTL board's (board_protocol.h).
  const board::HostMemoryMap& host_map() const { return host_map_; }
  const std::map<int, rtl::FrameMonitor>& monitors() const { return monitors_; }
  std::uint64_t corner_latency_cycles() const { return corner_latency_; }
  std::uint64_t syncs() const { return syncs_; }  // quantum-keeper synchronisations (simulation effort)
  // Points whose matching has started in all frames, as the RTL matcher counts them (the
  // watchdog's message); advances point by point with the matcher's local time.
  std::uint64_t points_started() const { return points_started_; }

 private:
  enum class Job { DownPrediction, DownImage, UpPairs, UpImage, DoneDropped };
  struct PciJob {
    Job job;
    int frame;
  };
  struct Pending {  // a captured frame on its way through the board
    int frame = 0;
    int memory = 0;
    bool dropped = false;
    bool stored = false;          // its field is in frame memory `memory`
    int list = -1;                // its corner-list bank's entry in list_release_, -1: lost
    sc_core::sc_time corners_ready;
    std::vector<Corner> corners;
  };

  static double us(const sc_core::sc_time& t) { return t.to_seconds() * 1e6; }
  void end_of_elaboration() override;
  void video_line(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void on_command();
  void match_thread();
  void pci_thread();
  void run_job(const PciJob& j);
  // One b_transport of `len` bytes through `socket`; a response error is an SC_ERROR.
  void transport(tlm_utils::simple_initiator_socket<AcceleratorLt>& socket, tlm::tlm_command cmd, std::uint64_t addr,
                 std::uint8_t* data, std::size_t len, sc_core::sc_time& delay);
  cv::Mat memory_view(int memory);  // W x H view of a frame memory (DMI)

  AcceleratorLtConfig config_;
  std::uint32_t frame_bytes_ = 0;
  board::HostMemoryMap host_map_;
  sc_core::sc_time t_pix_, t_fc_;
  tlm_utils::simple_initiator_socket<AcceleratorLt> mem_socket0{"mem_socket0"}, mem_socket1{"mem_socket1"},
      mem_socket2{"mem_socket2"}, pci_socket{"pci_socket"};
  std::uint8_t* dmi_[3] = {nullptr, nullptr, nullptr};

  // Frame grabber.
  int capturing_ = -1;          // image being written, -1: none
  bool capture_dropped_ = false;
  cv::Mat dropped_field_;       // a dropped field's pixels, for the corner detector only
  // Corner-list RAM (two banks, as the RTL's): when each written list frees its bank
  // (SC_MAX_TIME until the matcher knows). A list read out while two are in use is lost.
  std::vector<sc_core::sc_time> list_release_;
  int lists_in_use(const sc_core::sc_time& at) const;
  int memory_holder_[2] = {-1, -1};  // frame holding each frame memory until its image is up
  // Frames after capture, in order; the matcher's queue.
  std::deque<Pending> captured_;
  sc_core::sc_event captured_event_;
  // References: command i is for frame i; state per command.
  enum class Ref { Pending, None, Ready };
  std::map<int, Ref> refs_;
  int commands_ = 0;
  bool cmd_seen_ = false;
  sc_core::sc_event ref_event_;
  FixedHomography prediction_ = FixedHomography::identity();
  std::map<int, FixedHomography> predictions_;  // per reference, as it came down
  // PCI.
  std::deque<PciJob> jobs_;
  sc_core::sc_event job_event_;
  std::map<int, std::vector<std::uint8_t>> pair_records_;  // per frame, the header + records
  std::uint32_t done_frames_ = 0;

  std::map<int, rtl::FrameMonitor> monitors_;
  std::uint64_t corner_latency_ = 0, syncs_ = 0, points_started_ = 0;
};

// What the TLM view cannot do (same limits as the RTL's, check_rtl_config).
void check_tlm_config(const AcceleratorLtConfig& config);

}  // namespace uwme::tlmv
