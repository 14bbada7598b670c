#include "systemc_modules/accelerator/accelerator_lt.h"

#include <algorithm>

#include <tlm_utils/tlm_quantumkeeper.h>

namespace uwme::tlmv {

namespace {

std::size_t frame_bytes(const AcceleratorLtConfig& c) {
  return static_cast<std::size_t>(c.board.width) * static_cast<std::size_t>(c.board.height);
}

rtl::PciParams pci_params(const AcceleratorLtConfig& c) {
  rtl::PciParams p = c.board.pci;
  // Room for the host RAM layout (board_protocol.h).
  p.host_bytes =
      std::max<std::size_t>(p.host_bytes, board::HostMemoryMap(c.board.width, c.board.height, c.board.max_points, c.board.texture_on_board).total);
  return p;
}

BoardControllerLtParams board_params(const AcceleratorLtConfig& c) {
  BoardControllerLtParams p;
  p.width = c.board.width;
  p.height = c.board.height;
  p.max_points = c.board.max_points;
  p.pixel_hz = c.pixel_hz;
  p.memory_hz = c.board.sdram.clock_hz;
  p.pci_hz = c.board.pci.clock_hz;
  p.pci_bytes_per_clock = c.board.pci.bytes_per_clock;
  p.texture_on_board = c.board.texture_on_board;
  return p;
}

TextureUnitLtConfig texture_unit_config(const AcceleratorLtConfig& c) {
  TextureUnitLtConfig t;
  t.texture = c.board.texture;
  t.width = c.board.width;
  t.height = c.board.height;
  t.clock_hz = c.board.sdram.clock_hz;  // the unit runs on the memory clock
  return t;
}

const AcceleratorLtConfig& checked(const AcceleratorLtConfig& c) {
  check_tlm_config(c);
  return c;
}

}  // namespace

void check_tlm_config(const AcceleratorLtConfig& config) { rtl::check_rtl_config(config.board); }

AcceleratorLt::AcceleratorLt(const sc_core::sc_module_name& name, const AcceleratorLtConfig& config)
    : sc_core::sc_module(name),
      frame_grabber("frame_grabber", checked(config).board.width, config.board.height),
      corner_detector("corner_detector", config.board.algorithm, config.board.width, config.board.height),
      frame_memory0("frame_memory0", config.board.sdram, frame_bytes(config)),
      frame_memory1("frame_memory1", config.board.sdram, frame_bytes(config)),
      reference_memory("reference_memory", config.board.sdram, frame_bytes(config)),
      address_generator("address_generator", config.board.algorithm.match, config.board.width, config.board.height),
      matcher("matcher", config.board.algorithm.match, config.compute_hz),
      board("board", board_params(config)),
      pci("pci", pci_params(config)) {
  tlm_utils::tlm_quantumkeeper::set_global_quantum(config.quantum);
  // Camera -> frame grabber -> corner detector; both report to the board controller.
  video.bind(frame_grabber.video);
  frame_grabber.mem0.bind(frame_memory0.socket);
  frame_grabber.mem1.bind(frame_memory1.socket);
  frame_grabber.detector.bind(corner_detector.video);
  frame_grabber.status.bind(board.field_status);
  corner_detector.list.bind(board.corner_list);
  // Board controller: the grabber's memories, the address generator's registers, the
  // matcher, the PCI DMA, the uploader's and loader's memories.
  board.grabber_control.bind(frame_grabber.control);
  board.ag_control.bind(address_generator.control);
  board.match.bind(matcher.frame);
  board.dma.bind(pci.socket);
  board.up_mem0.bind(frame_memory0.socket);
  board.up_mem1.bind(frame_memory1.socket);
  board.ld_mem.bind(reference_memory.socket);
  // Matcher -> address generator -> the memories.
  matcher.windows.bind(address_generator.windows);
  address_generator.cur_mem0.bind(frame_memory0.socket);
  address_generator.cur_mem1.bind(frame_memory1.socket);
  address_generator.ref_mem.bind(reference_memory.socket);
  // Host registers.
  board.cmd_toggle_i(cmd_toggle_i);
  board.cmd_has_ref_i(cmd_has_ref_i);
  board.cmd_keep_ref_i(cmd_keep_ref_i);
  board.done_frames_o(done_frames_o);
  board.done_dropped_o(done_dropped_o);
  board.done_pairs_o(done_pairs_o);
  // The texture unit (partition.texture = board): the board sends it each matched frame's
  // pairs; it reads the frame's memory and the reference memory.
  if (config.board.texture_on_board) {
    texture_unit = std::make_unique<TextureUnitLt>("texture_unit", texture_unit_config(config));
    board.texture.bind(texture_unit->frame);
    texture_unit->cur_mem.bind(frame_memory0.socket);
    texture_unit->cur_mem.bind(frame_memory1.socket);
    texture_unit->ref_mem.bind(reference_memory.socket);
  }
}

}  // namespace uwme::tlmv
