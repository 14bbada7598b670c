// The accelerator board (thesis fig. 6.1), RTL view: every block of the chip and its
// three external memories, wired by signals, in four clock domains (docs/architecture.md):
//   pixel clock  pclk_i  (video.pixel_clock_mhz, 8 MHz)  field select, corner detector,
//                                                          frame grabber capture side
//   memory clock mclk_i  (SDRAM, 133.33 MHz)              SDRAMs, memory switch, frame
//                                                          grabber writer, address generator
//                                                          fetch, board sequencer
//   compute fc   fclk_i  (match.clock_mhz, 15 MHz)        address generator load side,
//                                                          matcher (PE array, PPE, max), pair RAM
//   PCI clock    pci_clk_i (pci.clock_mhz, 33 MHz)        PCI DMA, board PCI side
// Crossings: corner lists pixel -> memory (toggle + quasi-static RAM), window words
// memory -> fc (the address generator's dual-clock FIFO), pair RAM fc -> PCI (toggle),
// video words pixel -> memory (the grabber's Gray-code FIFO), reference and image
// PCI <-> memory (dual-clock FIFOs in the board controller).
#pragma once

#include <memory>
#include <string>

#include <systemc>

#include "reference_model/accelerator.h"
#include "reference_model/texture_unit.h"
#include "systemc_modules/board_controller/board_controller.h"
#include "systemc_modules/accelerator/memory_switch.h"
#include "systemc_modules/address_generator/address_generator.h"
#include "systemc_modules/common/sc_compat.h"
#include "systemc_modules/corner_detector/corner_detector.h"
#include "systemc_modules/frame_buffer/sdram.h"
#include "systemc_modules/frame_buffer/sdram_bus.h"
#include "systemc_modules/frame_grabber/frame_grabber.h"
#include "systemc_modules/matcher/matcher.h"
#include "systemc_modules/pci/pci_dma.h"
#include "systemc_modules/texture_unit/texture_unit.h"

namespace uwme::rtl {

struct AcceleratorConfig {
  int width = 420, height = 288;
  AcceleratorParams algorithm;  // corner + match parameters, as the reference model takes them
  SdramParams sdram;
  PciParams pci;
  int max_points = 256;
  int fields_per_frame = 1;  // fields of each PAL frame processed: 1 (field 1 only) or 2 (every field)
  // The texture unit on the board (partition.texture = board): after a frame's last match
  // result it decides every pair, and the records go up with its word (pair_record.h).
  bool texture_on_board = false;
  TextureUnitParams texture;
  bool pci_recheck_after_word = true;  // BoardParams (board_params.h); false for the twin tests
};

// Field select (thesis 6.3.2, table 6.7). One field per PAL frame (the default): vsync of
// field 2 (field_i = 1) is masked so that the corner detector and the frame grabber see
// one field per 40 ms; active video of field 2 is masked too. Every field
// (set_every_field(true), video.fields = 2): both parities pass, one field per 20 ms.
class FieldSelect : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> vsync_i{"vsync_i"}, field_i{"field_i"}, active_i{"active_i"};
  sc_core::sc_out<bool> vsync_o{"vsync_o"}, active_o{"active_o"};
  UWME_SC_HAS_PROCESS(FieldSelect);
  explicit FieldSelect(const sc_core::sc_module_name& name);
  // Before the simulation starts.
  void set_every_field(bool every) { every_field_ = every; }
  bool every_field() const { return every_field_; }

 private:
  void gate();
  bool every_field_ = false;
};

class Accelerator : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> pclk_i{"pclk_i"}, mclk_i{"mclk_i"}, fclk_i{"fclk_i"}, pci_clk_i{"pci_clk_i"};
  sc_core::sc_in<std::uint8_t> pixel_i{"pixel_i"};
  sc_core::sc_in<bool> hsync_i{"hsync_i"}, vsync_i{"vsync_i"}, field_i{"field_i"}, active_i{"active_i"};
  sc_core::sc_in<bool> cmd_toggle_i{"cmd_toggle_i"}, cmd_has_ref_i{"cmd_has_ref_i"}, cmd_keep_ref_i{"cmd_keep_ref_i"};
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};
  sc_core::sc_out<std::uint32_t> done_pairs_o{"done_pairs_o"};

  UWME_SC_HAS_PROCESS(Accelerator);
  Accelerator(const sc_core::sc_module_name& name, const AcceleratorConfig& config);

  const AcceleratorConfig& config() const { return config_; }

  FieldSelect field_select{"field_select"};
  CornerDetector corner_detector;
  FrameGrabber frame_grabber;
  Sdram frame_memory0, frame_memory1, reference_memory;
  MemorySwitch memory_switch;
  AddressGenerator address_generator;
  Matcher matcher;
  BoardController board;
  PciDma pci;
  // The texture unit (memory clock), with config.texture_on_board only: its pair and
  // result streams to the board's memory side, its cur_/ref_ read ports on the memory
  // switch (masters kTextureCurrent, kTextureReference), selected by the board in the
  // frame's texture phase only.
  std::unique_ptr<TextureUnit> texture_unit;

 private:
  // The wiring, one block at a time (the blocks' ports in the order of fig. 6.1).
  void bind_field_select();
  void bind_corner_detector();
  void bind_frame_grabber();
  void bind_memories();
  void bind_address_generator();
  void bind_matcher();
  void bind_board();
  void bind_pci();
  void bind_texture_unit();

  AcceleratorConfig config_;

  template <class T>
  using sig = sc_core::sc_signal<T>;
  // Field select -> corner detector, frame grabber.
  sig<bool> vsync_sel{"vsync_sel"}, active_sel{"active_sel"};
  // Corner detector -> board.
  sig<bool> corner_valid{"corner_valid"}, corner_last{"corner_last"}, field_done{"field_done"};
  sig<std::uint32_t> corner_addr{"corner_addr"}, corner_count{"corner_count"};
  sig<std::uint64_t> corner_p{"corner_p"};
  // Frame grabber status.
  sig<bool> frame_ready{"frame_ready"}, current_buffer{"current_buffer"}, previous_buffer{"previous_buffer"},
      current_valid{"current_valid"}, previous_valid{"previous_valid"}, writing_buffer{"writing_buffer"},
      ready_field{"ready_field"};
  // Switch master side (index = SwitchMaster) and slave side (index = SwitchSlave).
  SdramBuses m_bus;                  // masters <-> switch: m_req_<m> .. m_rdata_<m> (sdram_bus.h)
  SdramBuses s_bus{"s_", kSlaves};   // switch <-> SDRAMs: s_req_<s> .. s_rdata_<s>
  sc_core::sc_vector<sig<std::uint32_t>> sel{"sel"};  // created with the switch's initial selection
  // Board -> address generator corner port.
  sig<bool> ag_corner_valid{"ag_corner_valid"}, ag_corner_last{"ag_corner_last"}, ag_corner_ready{"ag_corner_ready"};
  sig<std::uint32_t> ag_corner_addr{"ag_corner_addr"};
  // The board's prediction registers to the address generator (Q39.24, eq. 4.3).
  sc_core::sc_vector<sig<std::int64_t>> ag_prediction{"ag_prediction", 9};
  sig<bool> ag_predict{"ag_predict"};
  // Address generator -> matcher.
  sig<bool> buf_we{"buf_we"}, buf_sel{"buf_sel"}, start{"start"}, match_ready{"match_ready"}, frame_done{"frame_done"};
  sig<std::uint16_t> buf_addr{"buf_addr"}, point_cx{"point_cx"}, point_cy{"point_cy"}, search_cx{"search_cx"},
      search_cy{"search_cy"};
  sig<std::uint32_t> buf_data{"buf_data"};  // up to 4 pixels, byte 0 at buf_addr
  sig<std::uint8_t> buf_count{"buf_count"};  // 1..4 valid bytes of buf_data
  // Matcher -> board.
  sig<bool> matcher_rst{"matcher_rst"}, matcher_busy{"matcher_busy"}, matcher_done{"matcher_done"},
      result_valid{"result_valid"}, result_ready{"result_ready"}, result_found{"result_found"},
      result_kept{"result_kept"};
  sig<std::uint16_t> result_cx{"result_cx"}, result_cy{"result_cy"}, result_rx{"result_rx"}, result_ry{"result_ry"};
  sig<std::int32_t> result_score{"result_score"};
  // Board <-> PCI DMA.
  sig<bool> dma_start{"dma_start"}, dma_dir{"dma_dir"}, dma_busy{"dma_busy"}, dma_done{"dma_done"};
  sig<std::uint32_t> dma_host_addr{"dma_host_addr"}, dma_len{"dma_len"};
  sig<std::uint32_t> down_data{"down_data"}, up_data{"up_data"};
  sig<bool> down_valid{"down_valid"}, down_ready{"down_ready"}, up_valid{"up_valid"}, up_ready{"up_ready"};
  // Board <-> texture unit, board <-> address generator's predicted centres (texture_on_board).
  std::unique_ptr<BoardTextureSignals> texture_sig;
};

// The AcceleratorConfig the board is built from, checked: throws std::invalid_argument
// naming what the RTL cannot do (e.g. match.prefilter, W·H not a multiple of 4).
void check_rtl_config(const AcceleratorConfig& config);

}  // namespace uwme::rtl
