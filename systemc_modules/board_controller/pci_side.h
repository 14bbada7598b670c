#pragma once
// Board controller, PCI domain (board_controller.h): the DMA job sequencer and the host
// registers. A host command (cmd_toggle_i) brings the prediction down into the
// prediction registers and the reference image through the down FIFO (only the
// prediction when the host keeps the reference, cmd_keep_ref_i; without a reference it
// only says so); either way the ref toggle tells the memory domain. A
// frame's results (results toggle) go up as the pair list from the pair RAM and the
// image through the up FIFO; then done_frames_o counts the frame (the host's interrupt).
// One DMA job at a time, in the order they were asked for. Between words it sleeps until
// the DMA's handshake or a FIFO pointer changes; after an edge that moved a word it makes
// that decision again in the next delta, with the inputs the next edge samples
// (BoardParams::pci_recheck_after_word; docs/rtl_io_memory.md).
#include <cstdint>
#include <deque>

#include <systemc>

#include "systemc_modules/board_controller/board_params.h"
#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/board_controller/matcher_side.h"
#include "systemc_modules/board_controller/texture_ports.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"

namespace uwme::rtl {

class BoardPciSide : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> pci_clk_i{"pci_clk_i"};
  // DMA engine (pci/pci_dma.h): job control and the device-side streams.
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
  sc_core::sc_in<bool> cmd_keep_ref_i{"cmd_keep_ref_i"};  // the reference stays: only the prediction comes
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};   // status of the last done frame
  sc_core::sc_out<std::uint32_t> done_pairs_o{"done_pairs_o"};
  // To the memory domain: a command complete, the prediction registers, "upload the
  // image", the FIFOs' PCI-side pointers (and their burst-granular progress, which
  // wakes the sleeping memory side once per burst's worth of data or room).
  sc_core::sc_out<bool> ref_toggle_o{"ref_toggle_o"};
  sc_core::sc_out<bool> ref_has_ref_o{"ref_has_ref_o"};  // quasi-static, with ref_toggle_o
  sc_core::sc_out<bool> ref_keep_o{"ref_keep_o"};        // quasi-static: the reference memory keeps its image
  sc_core::sc_vector<sc_core::sc_out<std::uint32_t>> prediction_o{"prediction_o", 2 * board::kPredictionWords};
  sc_core::sc_out<bool> image_toggle_o{"image_toggle_o"};
  sc_core::sc_out<std::uint32_t> down_wptr_gray_o{"down_wptr_gray_o"}, up_rptr_gray_o{"up_rptr_gray_o"};
  sc_core::sc_out<std::uint32_t> down_bursts_gray_o{"down_bursts_gray_o"}, up_bursts_gray_o{"up_bursts_gray_o"};
  // From the memory domain: a frame's results (toggle, quasi-static registers), pointers.
  sc_core::sc_in<bool> results_toggle_i{"results_toggle_i"};
  sc_core::sc_in<std::uint32_t> result_frame_i{"result_frame_i"};
  sc_core::sc_in<bool> result_dropped_i{"result_dropped_i"};
  sc_core::sc_in<std::uint32_t> result_pairs_i{"result_pairs_i"};
  sc_core::sc_in<std::uint32_t> down_rptr_gray_i{"down_rptr_gray_i"}, up_wptr_gray_i{"up_wptr_gray_i"};
  // From the pixel domain: a late broken-field status word.
  sc_core::sc_in<bool> retract_toggle_i{"retract_toggle_i"};
  sc_core::sc_in<std::uint32_t> retract_frame_i{"retract_frame_i"}, retract_status_i{"retract_status_i"};

  struct Shared {  // the crossing primitives and the monitors, owned by the board wrapper
    const PairRam& pair_ram;
    const TextureRam& texture_ram;  // with params.texture_on_board: the fourth word of each record
    CdcFifo& down_fifo;
    CdcFifo& up_fifo;
    FrameMonitorLog& log;
  };
  UWME_SC_HAS_PROCESS(BoardPciSide);
  BoardPciSide(const sc_core::sc_module_name& name, const BoardParams& params, const board::HostMemoryMap& host_map,
               const Shared& shared);
  std::uint64_t activations() const { return activations_; }

 private:
  enum class Job { None, DownPrediction, DownImage, UpPairs, UpImage };

  static double now_us() { return sc_core::sc_time_stamp().to_seconds() * 1e6; }
  void start_of_simulation() override;
  void on_pci();
  void take_command();
  void take_results();
  void move_words();
  void end_job();
  void record_job(FrameMonitor& mon, double t1);
  void command_done(FrameMonitor& mon, double t1);
  void start_next_job();
  void start_dma(bool up, std::uint32_t host_addr, std::uint32_t bytes);
  void drive_streams();
  void sleep_if_idle();

  BoardParams params_;
  std::uint32_t frame_bytes_ = 0;
  board::HostMemoryMap host_map_;
  Shared shared_;
  sc_core::sc_event_or_list wake_idle_, wake_word_;  // built once (see BoardPixelSide)
  ClockDemand demand_;
  bool wake_only_ = false;
  bool recheck_ = false;     // the next activation is the sleep check of the edge's next delta
  bool word_moved_ = false;  // a device-side word moved at this edge
  double pci_period_us_ = 0;
  std::uint64_t activations_ = 0;

  Synchroniser<bool> results_sync_, retract_sync_;
  Synchroniser<std::uint32_t> down_rptr_sync_, up_wptr_sync_;
  bool cmd_seen_ = false, results_seen_ = false, retract_seen_ = false;
  int retracted_frame_ = -1;             // reported dropped at its interrupt (late status word)
  std::uint32_t retracted_status_ = 0;
  std::deque<Job> jobs_;
  Job job_ = Job::None;
  bool dma_running_ = false, dma_start_ = false;
  double dma_t0_ = 0;
  std::uint32_t job_index_ = 0;
  int pci_frame_ = 0;                    // frame whose results are going up
  bool pci_dropped_ = false;
  std::uint32_t pci_pairs_ = 0;
  std::uint32_t done_frames_ = 0;
  std::uint32_t down_pushed_ = 0, up_popped_ = 0;
  bool down_ready_ = false, up_valid_ = false;
  int ref_frame_ = 0;                    // frame the next host command is for
  bool keep_ref_ = false;                // the running command keeps the reference (prediction only)
};

}  // namespace uwme::rtl
