// Board controller: the control unit of thesis fig. 6.1 that sequences one frame after
// another through the blocks, and the glue between the four clock domains (fig. 6.15,
// the frame schedule; docs/architecture.md "Data flow per frame").
//
// ---- Per frame k (image field k of the PAL stream) ----------------------------------
//  pixel domain  the corner detector reads its N corners out at the end of the field;
//                they are written into a corner-list RAM (two banks, k mod 2) and the
//                list toggle flips (bank, count and the measured corner cycles are
//                quasi-static registers).
//  memory domain (the frame grabber has written the field into frame memory m and
//                pulsed frame_ready) once the host's reference for frame k is in the
//                reference SDRAM (or the host said "no reference", frame 0): memory m
//                is switched to the address generator, the prediction registers are
//                loaded into it and the corner list is streamed into its corner port.
//  fc domain     the matcher's results are collected; kept pairs go into the pair RAM
//                as 3-word PCI records; after the last point's result the match toggle
//                flips.
//  memory domain the results toggle flips to the PCI side.
//  PCI domain    DMA up: the pair records (one header word = count, then per pair
//                cx|cy<<16, rx|ry<<16, score[21:0]|point<<22), then the current image,
//                read from memory m by the uploader through a dual-clock FIFO; memory m
//                goes back to the frame grabber; done_frames_o counts the frame
//                (the host's interrupt).
//  host          reads pairs and image, decides the next reference and writes the
//                command registers (cmd_toggle_i, cmd_has_ref_i): DMA down of the
//                prediction (9 Q39.24 words) into the prediction registers, then of the
//                reference image through a dual-clock FIFO into the reference SDRAM.
// Reservations: a completed frame holds its frame memory (the switch sinks the grabber's
// writes into it) until its image is up, and its corner-list bank until the list has been
// streamed (the memory side counts released banks back to the pixel side, Gray-coded).
// A frame whose frame memory or corner-list bank was still in use when its field came
// (the accelerator is behind), whose field the grabber did not complete, or whose field
// the corner detector found broken (video timing: its status word instead of a list,
// one per field the source started) is dropped: status registers say why, no matching,
// no image; a stored broken field's memory goes straight back to the grabber. A late
// status word (an extra line after the list was out) reaches the PCI side, which reports
// that frame dropped at its interrupt although it was matched and uploaded.
//
// Sleeping: each of the four processes sleeps while nothing can happen in its domain
// and releases its gated clock; the memory side is woken by the PCI side once per
// burst's worth of FIFO data or room (down_bursts_gray / up_bursts_gray), the PCI side
// by the DMA's stream handshakes between the words of a job (docs/clocks.md).
//
// Host memory (the PciDma's host buffer) is laid out as board::HostMemoryMap
// (board_protocol/board_protocol.h, shared with the TLM view and the host driver).
//
// Everything not hardware (per-frame timing monitors, schedule) is in FrameMonitor.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <systemc>

#include "reference_model/prediction.h"
#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/board_protocol/pair_record.h"
#include "systemc_modules/address_generator/address_generator.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/corner_detector/corner_detector.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"
#include "systemc_modules/matcher/matcher.h"

namespace uwme::rtl {

struct BoardParams {
  int width = 420, height = 288;
  int max_points = 256;       // corner-list RAM entries per bank (N ≤ this)
  int burst_words = 8;        // SDRAM bursts of the loader and uploader
  int fifo_depth = 16;        // dual-clock FIFOs PCI <-> memory
};

// Switch master and slave numbering (MemorySwitch in accelerator.cpp).
enum SwitchMaster : std::uint32_t {
  kGrabber0 = 0, kGrabber1 = 1, kAgCurrent = 2, kAgReference = 3, kUploader = 4, kLoader = 5, kMasters = 6
};
enum SwitchSlave : std::uint32_t { kFrameMemory0 = 0, kFrameMemory1 = 1, kReferenceMemory = 2, kSlaves = 3 };

class BoardController : public sc_core::sc_module {
 public:
  static constexpr std::uint32_t kNoMaster = 0xFFFFFFFFu;

  // Pixel domain.
  sc_core::sc_in<bool> pclk_i{"pclk_i"};
  sc_core::sc_in<bool> vsync_i{"vsync_i"};    // selected field's vsync (schedule monitor)
  sc_core::sc_in<bool> active_i{"active_i"};  // selected field's active video (corner-cycle monitor)
  sc_core::sc_in<bool> corner_valid_i{"corner_valid_i"};
  sc_core::sc_in<std::uint32_t> corner_addr_i{"corner_addr_i"};
  sc_core::sc_in<bool> corner_last_i{"corner_last_i"};
  sc_core::sc_in<bool> field_done_i{"field_done_i"};
  sc_core::sc_in<std::uint32_t> corner_count_i{"corner_count_i"};

  // Memory domain.
  sc_core::sc_in<bool> mclk_i{"mclk_i"};
  sc_core::sc_in<bool> frame_ready_i{"frame_ready_i"};
  sc_core::sc_in<bool> current_buffer_i{"current_buffer_i"};
  sc_core::sc_in<bool> writing_buffer_i{"writing_buffer_i"};
  sc_core::sc_vector<sc_core::sc_out<std::uint32_t>> sel_o{"sel_o", kSlaves};
  sc_core::sc_out<bool> ag_corner_valid_o{"ag_corner_valid_o"};
  sc_core::sc_out<std::uint32_t> ag_corner_addr_o{"ag_corner_addr_o"};
  sc_core::sc_out<bool> ag_corner_last_o{"ag_corner_last_o"};
  sc_core::sc_in<bool> ag_corner_ready_i{"ag_corner_ready_i"};
  // Uploader (reads a frame memory) and loader (writes the reference memory): SDRAM masters.
  SdramMasterPorts up_mem{"up_"};  // image uploader: up_req_o .. up_rdata_i (sdram_bus.h)
  SdramMasterPorts ld_mem{"ld_"};  // reference loader: ld_req_o .. ld_rdata_i

  // fc domain.
  sc_core::sc_in<bool> fclk_i{"fclk_i"};
  sc_core::sc_in<bool> ag_start_i{"ag_start_i"};            // observed: a point starts
  sc_core::sc_in<bool> ag_frame_done_i{"ag_frame_done_i"};  // observed: with the last start
  sc_core::sc_in<bool> result_valid_i{"result_valid_i"};
  sc_core::sc_out<bool> result_ready_o{"result_ready_o"};
  sc_core::sc_in<std::uint16_t> result_cx_i{"result_cx_i"}, result_cy_i{"result_cy_i"};
  sc_core::sc_in<std::uint16_t> result_rx_i{"result_rx_i"}, result_ry_i{"result_ry_i"};
  sc_core::sc_in<std::int32_t> result_score_i{"result_score_i"};
  sc_core::sc_in<bool> result_kept_i{"result_kept_i"};

  // PCI domain.
  sc_core::sc_in<bool> pci_clk_i{"pci_clk_i"};
  sc_core::sc_out<bool> dma_start_o{"dma_start_o"}, dma_dir_o{"dma_dir_o"};
  sc_core::sc_out<std::uint32_t> dma_host_addr_o{"dma_host_addr_o"}, dma_len_o{"dma_len_o"};
  sc_core::sc_in<bool> dma_busy_i{"dma_busy_i"}, dma_done_i{"dma_done_i"};
  sc_core::sc_in<std::uint32_t> down_data_i{"down_data_i"};
  sc_core::sc_in<bool> down_valid_i{"down_valid_i"};
  sc_core::sc_out<bool> down_ready_o{"down_ready_o"};
  sc_core::sc_out<std::uint32_t> up_data_o{"up_data_o"};
  sc_core::sc_out<bool> up_valid_o{"up_valid_o"};
  sc_core::sc_in<bool> up_ready_i{"up_ready_i"};
  // Host registers (PCI target writes) and the interrupt.
  sc_core::sc_in<bool> cmd_toggle_i{"cmd_toggle_i"};
  sc_core::sc_in<bool> cmd_has_ref_i{"cmd_has_ref_i"};
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};   // status of the last done frame
  sc_core::sc_out<std::uint32_t> done_pairs_o{"done_pairs_o"};

  // Crossing registers (exported by their domain; read by another through Synchronisers).
  sc_core::sc_signal<bool> list_toggle{"list_toggle"};        // pixel -> memory
  sc_core::sc_signal<std::uint32_t> list_released_gray{"list_released_gray"};  // memory -> pixel: banks freed (Gray)
  sc_core::sc_signal<bool> match_toggle{"match_toggle"};      // fc -> memory
  sc_core::sc_signal<bool> ref_toggle{"ref_toggle"};          // PCI -> memory: reference k complete on PCI
  sc_core::sc_signal<bool> results_toggle{"results_toggle"};  // memory -> PCI
  sc_core::sc_signal<bool> retract_toggle{"retract_toggle"};  // pixel -> PCI: a late broken-field status
  sc_core::sc_signal<bool> image_toggle{"image_toggle"};      // PCI -> memory: upload the image
  sc_core::sc_signal<std::uint32_t> down_wptr_gray{"down_wptr_gray"}, down_rptr_gray{"down_rptr_gray"};
  sc_core::sc_signal<std::uint32_t> up_wptr_gray{"up_wptr_gray"}, up_rptr_gray{"up_rptr_gray"};
  // Burst-granular progress of the PCI side of each FIFO (Gray-coded counts of words
  // pushed down / popped up, divided by burst_words): what wakes the sleeping memory
  // side, once per burst's worth of data or room instead of once per word.
  sc_core::sc_signal<std::uint32_t> down_bursts_gray{"down_bursts_gray"}, up_bursts_gray{"up_bursts_gray"};

  UWME_SC_HAS_PROCESS(BoardController);
  // ag, matcher: read for the frame monitors only (instrumentation, not ports).
  BoardController(const sc_core::sc_module_name& name, const BoardParams& params, AddressGenerator& ag,
                  const Matcher& matcher);

  // Where the DMA finds and puts each block in host RAM (W, H and max_points).
  const board::HostMemoryMap& host_map() const { return host_map_; }

  // Monitors of finished frames (in order), and a callback when a frame is done.
  const std::map<int, FrameMonitor>& monitors() const { return monitors_; }
  FrameMonitor& monitor(int frame) { return monitors_[frame]; }
  std::uint64_t corner_latency_cycles() const { return corner_latency_; }
  void set_latency_probe(std::function<std::uint64_t()> latency) { latency_probe_ = std::move(latency); }
  std::uint64_t mem_activations() const { return mem_activations_; }
  std::uint64_t pci_activations() const { return pci_activations_; }

 private:
  static double now_us() { return sc_core::sc_time_stamp().to_seconds() * 1e6; }
  void start_of_simulation() override;

  // What each sleeping process waits for, as event lists built once at the start of
  // simulation: next_trigger(a | b | ...) would allocate a list at every sleep and free
  // it at the wake (docs/performance.md). next_trigger keeps a pointer to a list, so
  // they live as long as the module.
  sc_core::sc_event_or_list wake_pixel_, wake_memory_, wake_fc_, wake_pci_idle_, wake_pci_word_;

  struct ListInfo {
    int frame = 0;
    int bank = 0;
    std::uint32_t count = 0;
    bool grabbed = false;       // the grabber completed a field into a free memory
    int memory = 0;
    board::DropReason drop = board::DropReason::none;
    std::uint32_t field_status = 0;  // with DropReason::video_timing: the detector's status word
    bool list_lost = false;     // no free corner-list bank when the list was read out
    bool stored = false;        // its field is in frame memory `memory` (reserved for it)
  };
  struct Grabbed {
    int memory;
    bool ok;
  };
  enum class MemPhase { Idle, Stream, Match };
  enum class PciJob { None, DownPrediction, DownImage, UpPairs, UpImage };

  void on_pixel();
  void on_memory();
  void on_fc();
  void on_pci();
  void memory_loader();
  void memory_uploader();
  bool upload_can_issue() const;
  bool loader_can_issue() const;
  std::uint32_t loader_burst() const;
  void finish_frame(std::uint32_t pairs);
  void release_list();
  void start_dma(bool up, std::uint32_t host_addr, std::uint32_t bytes);

  BoardParams params_;
  AddressGenerator& ag_;
  const Matcher& matcher_;
  std::uint32_t frame_bytes_ = 0, frame_words_ = 0;
  board::HostMemoryMap host_map_;

  // Pixel domain.
  std::vector<std::uint32_t> list_ram_[2];
  int list_bank_ = 0;
  std::uint32_t list_fill_ = 0;
  int fields_ = 0;                       // image fields seen (frame index of the next one)
  bool pixel_wake_only_ = false;
  // Quasi-static list registers (written before list_toggle flips).
  int list_reg_bank_ = 0, list_reg_frame_ = 0;
  std::uint32_t list_reg_count_ = 0;
  bool list_reg_lost_ = false;
  std::uint32_t list_reg_status_ = 0;    // broken-field status word (corner_detector.h), 0: a list
  int retract_reg_frame_ = -1;           // quasi-static, with retract_toggle
  std::uint32_t retract_reg_status_ = 0;
  std::uint32_t lists_written_ = 0;      // lists stored in a bank (pixel side)
  Synchroniser<std::uint32_t> released_sync_;
  bool list_open_ = false, list_lost_ = false;

  // Memory domain.
  Synchroniser<bool> list_sync_, match_sync_, ref_sync_, image_sync_;
  Synchroniser<std::uint32_t> down_wptr_sync_, up_rptr_sync_;
  bool list_seen_ = false, match_seen_ = false, ref_seen_ = false, image_seen_ = false;
  std::deque<ListInfo> lists_;
  std::deque<Grabbed> grabbed_;           // fields the grabber completed, oldest first
  bool memory_busy_[2] = {false, false};  // matched or uploaded: not the grabber's
  bool field_ok_[2] = {true, true};       // the field being written into memory m found it free
  bool writing_ = false;
  std::uint32_t ref_words_ = 0;           // reference words written to SDRAM for the pending command
  bool ref_pending_ = false;              // ref_toggle seen, waiting for the last words
  bool ref_pending_has_ref_ = false;
  std::deque<bool> ready_has_ref_;
  MemPhase phase_ = MemPhase::Idle;
  ListInfo cur_;
  std::uint32_t stream_index_ = 0;
  std::uint32_t lists_released_ = 0;     // banks given back to the pixel side
  std::uint64_t ag_stall_seen_ = 0;
  std::uint64_t array_steps_seen_ = 0, points_seen_ = 0;
  bool corner_valid_ = false;
  bool m_wake_only_ = false;
  // Loader (PCI down FIFO -> reference SDRAM).
  bool ld_busy_ = false;
  std::uint32_t ld_left_ = 0;
  // Uploader (frame SDRAM -> PCI up FIFO).
  bool up_active_ = false;
  int up_memory_ = 0;
  std::uint32_t up_next_ = 0, up_received_ = 0, up_in_flight_ = 0;
  bool up_req_ = false;
  // Quasi-static results registers (written before results_toggle flips).
  int res_frame_ = 0, res_memory_ = 0;
  bool res_dropped_ = false;
  std::uint32_t res_pairs_ = 0;

  // fc domain.
  std::vector<PairRecord> pair_ram_;
  std::uint32_t fc_starts_ = 0, fc_results_ = 0, fc_pairs_ = 0;
  bool fc_last_seen_ = false, fc_open_ = false;
  bool fc_wake_only_ = false;
  double fc_first_start_us_ = 0, fc_last_start_us_ = 0, fc_last_result_us_ = 0;
  std::uint32_t fc_pairs_reg_ = 0;       // quasi-static, with match_toggle

  // PCI domain.
  CdcFifo down_fifo_, up_fifo_;
  Synchroniser<bool> cmd_sync_, results_sync_, retract_sync_;
  bool retract_seen_ = false;
  int retracted_frame_ = -1;             // reported dropped at its interrupt (late status word)
  std::uint32_t retracted_status_ = 0;
  Synchroniser<std::uint32_t> down_rptr_sync_, up_wptr_sync_;
  bool cmd_seen_ = false, results_seen_ = false;
  std::deque<PciJob> jobs_;
  PciJob job_ = PciJob::None;
  bool dma_running_ = false, dma_start_ = false;
  double dma_t0_ = 0;
  std::uint32_t job_words_ = 0, job_index_ = 0;
  board::PredictionWords prediction_words_{};  // the prediction registers
  bool pending_has_ref_ = false;
  int pci_frame_ = 0;                    // frame whose results are going up
  bool pci_dropped_ = false;
  std::uint32_t pci_pairs_ = 0;
  std::uint32_t done_frames_ = 0;
  std::uint32_t down_pushed_ = 0, up_popped_ = 0;
  bool down_ready_ = false, up_valid_ = false;
  bool p_wake_only_ = false;
  int pci_ref_frame_ = 0;                // frame the next host command is for

  // Each process demands its (gated) clock while awake (docs/clocks.md).
  ClockDemand pixel_demand_, memory_demand_, fc_demand_, pci_demand_;

  std::map<int, FrameMonitor> monitors_;
  std::uint64_t corner_latency_ = 0;
  std::function<std::uint64_t()> latency_probe_;
  double vsync_us_ = 0, last_pixel_us_ = 0;
  double pclk_period_us_ = 0, fclk_period_us_ = 0, pci_period_us_ = 0;  // from the bound clocks, at start of simulation
  bool active_seen_ = false;
  std::uint64_t mem_activations_ = 0, pci_activations_ = 0;
};

}  // namespace uwme::rtl
