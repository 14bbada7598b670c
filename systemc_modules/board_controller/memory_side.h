#pragma once
// Board controller, memory domain (board_controller.h): the frame sequencer, the
// reference loader and the image uploader.
//   Sequencer: pairs each corner list (from the pixel domain) with the field the frame
//     grabber stored; once the host's reference for that frame is in the reference
//     SDRAM (or the host said "no reference"), switches the frame memory to the address
//     generator, drives the prediction registers to it and streams the corner list into
//     its corner port; after the matcher's last result (match toggle from the fc
//     domain) writes the result registers and flips the results toggle to the PCI domain.
//   Texture phase (params.texture_on_board; thesis 4.4 in hardware): between the match
//     toggle and the results toggle the frame memory and the reference SDRAM are switched
//     to the texture unit (the address generator is idle: its last fetch came before the
//     last start), the frame's kept pairs are streamed from the pair RAM (quasi-static once
//     the match toggle has crossed) into the unit, each with its unclamped predicted
//     centre read from the address generator's register file by the record's point index
//     (a frame without pairs sends the unit's in_empty marker), and every result goes into
//     the texture-word RAM in record order. The next frame's matching waits for its end.
//     Frames without matching (no reference, dropped) have no texture phase.
//   Loader: PCI down FIFO -> reference SDRAM, bursts of at most burst_words.
//   Uploader: frame SDRAM -> PCI up FIFO when the PCI domain asks for the image (image
//     toggle); then the frame memory goes back to the grabber.
// Reservations: a complete frame holds its frame memory (the switch sinks the grabber's
// writes into it) until its image is up, and its corner-list bank until its list has been
// streamed (counted back to the pixel domain, Gray-coded). Frames found late, broken or
// incomplete are dropped here, with their board::DropReason.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>

#include <systemc>

#include "systemc_modules/address_generator/address_generator.h"
#include "systemc_modules/board_controller/board_params.h"
#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/board_controller/matcher_side.h"
#include "systemc_modules/board_controller/pixel_side.h"
#include "systemc_modules/board_controller/texture_ports.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/clock/gated_clock.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"
#include "systemc_modules/matcher/matcher.h"

namespace uwme::rtl {

class BoardMemorySide : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> mclk_i{"mclk_i"};
  // Frame grabber and memory switch.
  sc_core::sc_in<bool> frame_ready_i{"frame_ready_i"};
  sc_core::sc_in<bool> current_buffer_i{"current_buffer_i"};
  sc_core::sc_in<bool> writing_buffer_i{"writing_buffer_i"};
  sc_core::sc_vector<sc_core::sc_out<std::uint32_t>> sel_o{"sel_o", kSlaves};
  // Address generator: corner port and prediction registers.
  sc_core::sc_out<bool> ag_corner_valid_o{"ag_corner_valid_o"};
  sc_core::sc_out<std::uint32_t> ag_corner_addr_o{"ag_corner_addr_o"};
  sc_core::sc_out<bool> ag_corner_last_o{"ag_corner_last_o"};
  sc_core::sc_in<bool> ag_corner_ready_i{"ag_corner_ready_i"};
  sc_core::sc_vector<sc_core::sc_out<std::int64_t>> ag_prediction_o{"ag_prediction_o", board::kPredictionWords};
  sc_core::sc_out<bool> ag_predict_o{"ag_predict_o"};  // the prediction registers hold one
  SdramMasterPorts up_mem{"up_"};  // image uploader: up_req_o .. up_rdata_i (sdram_bus.h)
  SdramMasterPorts ld_mem{"ld_"};  // reference loader: ld_req_o .. ld_rdata_i
  // From the pixel domain: the list toggle and registers; back: banks released.
  sc_core::sc_in<bool> list_toggle_i{"list_toggle_i"};
  sc_core::sc_in<bool> list_bank_i{"list_bank_i"};
  sc_core::sc_in<std::uint32_t> list_frame_i{"list_frame_i"}, list_count_i{"list_count_i"};
  sc_core::sc_in<bool> list_lost_i{"list_lost_i"};
  sc_core::sc_in<std::uint32_t> list_status_i{"list_status_i"};
  sc_core::sc_out<std::uint32_t> list_released_gray_o{"list_released_gray_o"};
  // From the fc domain: the frame's last result.
  sc_core::sc_in<bool> match_toggle_i{"match_toggle_i"};
  sc_core::sc_in<std::uint32_t> match_pairs_i{"match_pairs_i"};
  // From the PCI domain: a host command complete on PCI (with or without a reference),
  // the prediction registers, "upload the image", the FIFO pointers.
  sc_core::sc_in<bool> ref_toggle_i{"ref_toggle_i"};
  sc_core::sc_in<bool> ref_has_ref_i{"ref_has_ref_i"};
  sc_core::sc_in<bool> ref_keep_i{"ref_keep_i"};  // the reference memory keeps its image: no words come
  sc_core::sc_vector<sc_core::sc_in<std::uint32_t>> prediction_i{"prediction_i", 2 * board::kPredictionWords};
  sc_core::sc_in<bool> image_toggle_i{"image_toggle_i"};
  sc_core::sc_in<std::uint32_t> down_wptr_gray_i{"down_wptr_gray_i"}, up_rptr_gray_i{"up_rptr_gray_i"};
  sc_core::sc_in<std::uint32_t> down_bursts_gray_i{"down_bursts_gray_i"}, up_bursts_gray_i{"up_bursts_gray_i"};
  // To the PCI domain: a frame's results (toggle and quasi-static registers), FIFO pointers.
  sc_core::sc_out<bool> results_toggle_o{"results_toggle_o"};
  sc_core::sc_out<std::uint32_t> result_frame_o{"result_frame_o"};
  sc_core::sc_out<bool> result_dropped_o{"result_dropped_o"};
  sc_core::sc_out<std::uint32_t> result_pairs_o{"result_pairs_o"};
  sc_core::sc_out<std::uint32_t> down_rptr_gray_o{"down_rptr_gray_o"}, up_wptr_gray_o{"up_wptr_gray_o"};
  // The texture unit and the predicted-centre read port; null without params.texture_on_board.
  std::unique_ptr<BoardTexturePorts> texture;

  struct Shared {  // the crossing primitives and the monitors, owned by the board wrapper
    const CornerListRam& list_ram;
    CdcFifo& down_fifo;
    CdcFifo& up_fifo;
    FrameMonitorLog& log;
    const PairRam& pair_ram;   // read in the texture phase
    TextureRam& texture_ram;   // written in the texture phase
  };
  UWME_SC_HAS_PROCESS(BoardMemorySide);
  // ag, matcher: read for the frame monitors only (instrumentation).
  BoardMemorySide(const sc_core::sc_module_name& name, const BoardParams& params, const Shared& shared,
                  const AddressGenerator& ag, const Matcher& matcher);
  std::uint64_t activations() const { return activations_; }

 private:
  struct ListInfo {
    int frame = 0;
    int bank = 0;
    std::uint32_t count = 0;
    bool grabbed = false;       // not dropped: stored in a free memory, its list kept, timing sound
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
  enum class Phase { Idle, Stream, Match, Texture };

  static double now_us() { return sc_core::sc_time_stamp().to_seconds() * 1e6; }
  void start_of_simulation() override;
  void on_memory();
  void watch_grabber();
  void take_list();
  void take_reference();
  void sequence();
  void start_frame();
  void stream_corners();
  void end_match();
  void record_match(FrameMonitor& mon);
  void begin_texture(std::uint32_t pairs);
  void texture_step();
  void end_texture();
  bool texture_waiting() const;
  bool can_sleep() const;
  void loader();
  void uploader();
  bool upload_can_issue() const;
  bool loader_can_issue() const;
  std::uint32_t loader_burst() const;
  std::uint32_t upload_burst() const;
  void finish_frame(std::uint32_t pairs);
  void release_list();
  void give_back(int memory);

  BoardParams params_;
  std::uint32_t frame_words_ = 0;
  Shared shared_;
  const AddressGenerator& ag_;
  const Matcher& matcher_;
  sc_core::sc_event_or_list wake_;
  ClockDemand demand_;
  bool wake_only_ = false;
  std::uint64_t activations_ = 0;

  Synchroniser<bool> list_sync_, match_sync_, ref_sync_, image_sync_;
  Synchroniser<std::uint32_t> down_wptr_sync_, up_rptr_sync_;
  bool list_seen_ = false, match_seen_ = false, ref_seen_ = false, image_seen_ = false;
  std::deque<ListInfo> lists_;
  std::deque<Grabbed> grabbed_;           // fields the grabber completed, oldest first
  board::FrameMemoryReservations memories_;  // matched or uploaded: not the grabber's
  bool field_ok_[board::kFrameMemories] = {true, true};  // the field being written into memory m found it free
  bool writing_ = false;
  std::uint32_t ref_words_ = 0;           // reference words written to SDRAM for the pending command
  bool ref_pending_ = false;              // ref_toggle seen, waiting for the last words
  bool ref_pending_has_ref_ = false, ref_pending_keep_ = false;
  std::deque<bool> ready_has_ref_;
  Phase phase_ = Phase::Idle;
  ListInfo cur_;
  std::uint32_t stream_index_ = 0;
  std::uint32_t lists_released_ = 0;     // banks given back to the pixel side
  std::uint64_t ag_stall_seen_ = 0;
  std::uint64_t array_steps_seen_ = 0, points_seen_ = 0;
  bool corner_valid_ = false;
  // Loader.
  bool ld_busy_ = false;
  std::uint32_t ld_left_ = 0;
  // Uploader.
  bool up_active_ = false;
  int up_memory_ = 0;
  std::uint32_t up_next_ = 0, up_received_ = 0, up_in_flight_ = 0;
  bool up_req_ = false;
  int result_memory_ = 0;                // the frame memory of the frame whose results went to PCI
  // Texture phase.
  std::uint32_t tx_pairs_ = 0;            // the frame's pair records (match_pairs)
  std::uint32_t tx_sent_ = 0, tx_taken_ = 0;  // input transfers, results taken
  bool tx_valid_ = false, tx_res_ready_ = false;
  bool tx_finishing_ = false;             // last result taken: the unit's counters are read at the next edge
  std::int64_t pred_for_ = -1;            // the record whose point index is on pred_point_o
  int pred_age_ = 0;                      // edges since pred_point_o was written (the read is valid after one)
  std::uint64_t tx_compute_seen_ = 0, tx_fetch_seen_ = 0;  // the unit's cumulative counters at the last frame
};

}  // namespace uwme::rtl
