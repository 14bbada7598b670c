#pragma once
// The accelerator board (thesis fig. 6.1), loosely-timed TLM-2.0 view: the netlist of the
// same blocks as the RTL view (accelerator.h), each block's LT view in its own folder,
// bound by TLM-2.0 sockets instead of pins (docs/tlm.md):
//
//   camera ─video─▶ frame_grabber ─detector─▶ corner_detector ─list─▶ board
//   frame_grabber ─status─▶ board ─grabber_control─▶ frame_grabber   (fields; memory release)
//   frame_grabber ─mem0/1─▶ frame_memory0/1                            (line writes)
//   board ─match─▶ matcher ─windows─▶ address_generator ─DMI─▶ frame_memory0/1, reference_memory
//   board ─ag_control─▶ address_generator                              (memory select, prediction)
//   board ─dma─▶ pci ◀─▶ host RAM; board ─up_mem0/1, ld_mem (DMI)─▶ the memories
//   board ─texture─▶ texture_unit ─cur_mem, ref_mem─▶ frame_memory0/1, reference_memory
//                                                      (partition.texture = board only)
//
// Host registers (cmd_toggle_i, cmd_has_ref_i) and status registers (done_*) are the
// RTL's signals, bound to the board controller, so testbench/host_driver.h drives both
// views unchanged.
#include <cstdint>
#include <map>
#include <memory>

#include <systemc>
#include <tlm>

#include "systemc_modules/accelerator/accelerator.h"
#include "systemc_modules/address_generator/address_generator_lt.h"
#include "systemc_modules/board_controller/board_controller_lt.h"
#include "systemc_modules/corner_detector/corner_detector_lt.h"
#include "systemc_modules/frame_buffer/sdram_lt.h"
#include "systemc_modules/frame_grabber/frame_grabber_lt.h"
#include "systemc_modules/matcher/matcher_lt.h"
#include "systemc_modules/pci/pci_dma_lt.h"
#include "systemc_modules/texture_unit/texture_unit_lt.h"

namespace uwme::tlmv {

struct AcceleratorLtConfig {
  rtl::AcceleratorConfig board;    // the RTL view's configuration (same keys)
  double pixel_hz = 8.0e6, compute_hz = 15.0e6;
  sc_core::sc_time quantum = sc_core::sc_time(10, sc_core::SC_US);  // temporal decoupling
};

class AcceleratorLt : public sc_core::sc_module {
 public:
  tlm::tlm_target_socket<> video{"video"};  // the camera's lines, to the frame grabber
  // Host registers, bound to the board controller's.
  sc_core::sc_in<bool> cmd_toggle_i{"cmd_toggle_i"}, cmd_has_ref_i{"cmd_has_ref_i"}, cmd_keep_ref_i{"cmd_keep_ref_i"};
  sc_core::sc_out<std::uint32_t> done_frames_o{"done_frames_o"}, done_pairs_o{"done_pairs_o"};
  sc_core::sc_out<bool> done_dropped_o{"done_dropped_o"};

  AcceleratorLt(const sc_core::sc_module_name& name, const AcceleratorLtConfig& config);

  FrameGrabberLt frame_grabber;
  CornerDetectorLt corner_detector;
  SdramLt frame_memory0, frame_memory1, reference_memory;
  AddressGeneratorLt address_generator;
  MatcherLt matcher;
  BoardControllerLt board;
  PciDmaLt pci;
  std::unique_ptr<TextureUnitLt> texture_unit;  // null unless config.board.texture_on_board

  // The host RAM layout, the same as the RTL board's (board_protocol.h).
  const board::HostMemoryMap& host_map() const { return board.host_map(); }
  const std::map<int, rtl::FrameMonitor>& monitors() const { return board.monitors(); }
  std::uint64_t corner_latency_cycles() const { return corner_detector.latency_cycles(); }
  std::uint64_t syncs() const { return matcher.syncs(); }  // quantum-keeper synchronisations (simulation effort)
  std::uint64_t points_started() const { return matcher.points_started(); }
};

// What the TLM view cannot do (same limits as the RTL's, check_rtl_config).
void check_tlm_config(const AcceleratorLtConfig& config);

}  // namespace uwme::tlmv
