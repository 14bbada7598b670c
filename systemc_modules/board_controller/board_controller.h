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
//  memory domain with the texture unit on the board (partition.texture = board): the
//                texture phase (memory_side.h): the kept pairs through the unit, its
//                words into the texture-word RAM (memory -> PCI, quasi-static);
//                then the results toggle flips to the PCI side.
//  PCI domain    DMA up: the pair records (one header word = count, then per pair
//                cx|cy<<16, rx|ry<<16, score[21:0]|point<<22, and with the texture unit
//                its word from the texture-word RAM), then the current image,
//                read from memory m by the uploader through a dual-clock FIFO; memory m
//                goes back to the frame grabber; done_frames_o counts the frame
//                (the host's interrupt).
//  host          reads pairs and image, decides the next reference and writes the
//                command registers (cmd_toggle_i, cmd_has_ref_i, cmd_keep_ref_i): DMA
//                down of the prediction (9 Q39.24 words) into the prediction registers,
//                then of the reference image through a dual-clock FIFO into the
//                reference SDRAM, unless the host keeps the reference the board has.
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
// Structure: one module per clock domain inside this wrapper — BoardPixelSide
// (pixel_side.h), BoardMemorySide (memory_side.h), BoardMatcherSide (matcher_side.h),
// BoardPciSide (pci_side.h). Everything that passes between them is a signal of this
// wrapper (a toggle with its quasi-static registers, or a Gray-coded count) or one of
// the cdc.h primitives it owns: the corner-list RAM (pixel -> memory), the pair RAM
// (fc -> PCI) and the two dual-clock FIFOs (PCI <-> memory). The prediction registers
// (written by the PCI side's DMA) reach the address generator through the memory side's
// ports ag_prediction_o / ag_predict_o.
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

#include <cstdint>
#include <map>
#include <memory>

#include <systemc>

#include "systemc_modules/address_generator/address_generator.h"
#include "systemc_modules/board_controller/board_params.h"
#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_controller/frame_monitor.h"
#include "systemc_modules/board_controller/matcher_side.h"
#include "systemc_modules/board_controller/memory_side.h"
#include "systemc_modules/board_controller/pci_side.h"
#include "systemc_modules/board_controller/pixel_side.h"
#include "systemc_modules/board_controller/texture_ports.h"
#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"
#include "systemc_modules/matcher/matcher.h"

namespace uwme::rtl {

class BoardController : public sc_core::sc_module {
 public:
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
  sc_core::sc_in<bool> cmd_keep_ref_i{"cmd_keep_ref_i"};  // the reference stays: only the prediction comes
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};   // status of the last done frame
  sc_core::sc_out<std::uint32_t> done_pairs_o{"done_pairs_o"};

  // The prediction registers to the address generator (memory domain; Q39.24, eq. 4.3).
  sc_core::sc_vector<sc_core::sc_out<std::int64_t>> ag_prediction_o{"ag_prediction_o", board::kPredictionWords};
  sc_core::sc_out<bool> ag_predict_o{"ag_predict_o"};
  // The texture unit's streams and the address generator's predicted-centre read port
  // (memory domain; texture_ports.h); null without params.texture_on_board.
  std::unique_ptr<BoardTexturePorts> texture;

  // Crossings between the domain modules (each written by one domain, read by another
  // through Synchronisers; the registers beside a toggle are quasi-static).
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
  // With list_toggle: the list's bank, frame, count, lost flag and broken-field status.
  sc_core::sc_signal<bool> list_bank{"list_bank"}, list_lost{"list_lost"};
  sc_core::sc_signal<std::uint32_t> list_frame{"list_frame"}, list_count{"list_count"}, list_status{"list_status"};
  // With retract_toggle: the frame and its status word.
  sc_core::sc_signal<std::uint32_t> retract_frame{"retract_frame"}, retract_status{"retract_status"};
  sc_core::sc_signal<std::uint32_t> match_pairs{"match_pairs"};  // with match_toggle
  // With results_toggle: the frame, whether it is dropped, its pair count.
  sc_core::sc_signal<std::uint32_t> result_frame{"result_frame"}, result_pairs{"result_pairs"};
  sc_core::sc_signal<bool> result_dropped{"result_dropped"};
  // With ref_toggle: whether the command brought a reference; the prediction registers
  // (18 words as the DMA brought them down, low word first).
  sc_core::sc_signal<bool> ref_has_ref{"ref_has_ref"}, ref_keep{"ref_keep"};
  sc_core::sc_vector<sc_core::sc_signal<std::uint32_t>> prediction{"prediction", 2 * board::kPredictionWords};

  // ag, matcher: read for the frame monitors only (instrumentation, not ports).
  BoardController(const sc_core::sc_module_name& name, const BoardParams& params, const AddressGenerator& ag,
                  const Matcher& matcher);

  // Where the DMA finds and puts each block in host RAM (W, H and max_points).
  const board::HostMemoryMap& host_map() const { return host_map_; }

  // Monitors of finished frames (in order).
  const std::map<int, FrameMonitor>& monitors() const { return log_.frames; }
  FrameMonitor& monitor(int frame) { return log_.frames[frame]; }
  std::uint64_t corner_latency_cycles() const { return log_.corner_latency; }
  void set_latency_probe(std::function<std::uint64_t()> latency) { log_.latency_probe = std::move(latency); }
  // The texture unit's cumulative compute_cycles() and fetch_cycles() (its frames' monitors).
  void set_texture_probes(std::function<std::uint64_t()> compute, std::function<std::uint64_t()> fetch) {
    log_.texture_compute_probe = std::move(compute);
    log_.texture_fetch_probe = std::move(fetch);
  }
  std::uint64_t mem_activations() const { return memory_side.activations(); }
  std::uint64_t pci_activations() const { return pci_side.activations(); }

 private:
  static BoardParams checked(const BoardParams& params);
  void bind_pixel_side();
  void bind_memory_side();
  void bind_matcher_side();
  void bind_pci_side();

  BoardParams params_;
  board::HostMemoryMap host_map_;
  // The crossing primitives (cdc.h) between the domain modules, and the monitors.
  CornerListRam list_ram_;
  PairRam pair_ram_;
  TextureRam texture_ram_;  // memory -> PCI: the texture unit's word per record (texture_on_board)
  CdcFifo down_fifo_, up_fifo_;
  FrameMonitorLog log_;

 public:
  // One module per clock domain (declared after what they share: built in this order).
  BoardPixelSide pixel_side;
  BoardMemorySide memory_side;
  BoardMatcherSide matcher_side;
  BoardPciSide pci_side;
};

}  // namespace uwme::rtl
