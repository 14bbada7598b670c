#include "systemc_modules/accelerator/accelerator.h"

#include <stdexcept>

namespace uwme::rtl {

namespace {

CornerDetectorParams detector_params(const AcceleratorConfig& c) {
  CornerDetectorParams p;
  p.width = c.width;
  p.height = c.height;
  p.corner = c.algorithm.corner;
  return p;
}

FrameGrabberParams grabber_params(const AcceleratorConfig& c) {
  FrameGrabberParams p;
  p.width = c.width;
  p.height = c.height;
  return p;
}

AddressGeneratorParams ag_params(const AcceleratorConfig& c) {
  AddressGeneratorParams p;
  p.match = c.algorithm.match;
  p.width = c.width;
  p.height = c.height;
  p.max_burst = c.sdram.max_burst;
  p.corner_fifo_depth = c.max_points;
  p.keep_predicted = c.texture_on_board;  // the texture unit's window check takes the unclamped centre
  return p;
}

MatcherParams matcher_params(const AcceleratorConfig& c) {
  MatcherParams p;
  p.match = c.algorithm.match;
  return p;
}

BoardParams board_params(const AcceleratorConfig& c) {
  BoardParams p;
  p.width = c.width;
  p.height = c.height;
  p.max_points = c.max_points;
  p.burst_words = c.sdram.max_burst;
  p.texture_on_board = c.texture_on_board;
  p.pci_recheck_after_word = c.pci_recheck_after_word;
  return p;
}

TextureUnitConfig texture_params(const AcceleratorConfig& c) {
  TextureUnitConfig t;
  t.texture = c.texture;
  t.width = c.width;
  t.height = c.height;
  t.max_burst = c.sdram.max_burst;
  t.max_pairs = c.max_points;
  return t;
}

int switch_masters(const AcceleratorConfig& c) {
  return static_cast<int>(c.texture_on_board ? kMastersWithTexture : kMasters);
}

std::vector<bool> switch_sinks(const AcceleratorConfig& c) {
  std::vector<bool> sink = {true, true, false, false, false, false};  // the grabber's ports cannot wait
  sink.resize(static_cast<std::size_t>(switch_masters(c)), false);
  return sink;
}

PciParams pci_params(const AcceleratorConfig& c, std::uint32_t host_bytes) {
  PciParams p = c.pci;
  p.host_bytes = host_bytes;
  // The board's PCI side sleeps between the words of a transfer too, so the PCI clock
  // can stop in the wait states (docs/clocks.md).
  p.release_clock_in_transfer = true;
  return p;
}

}  // namespace

void check_rtl_config(const AcceleratorConfig& c) {
  if (c.algorithm.prefilter)
    throw std::invalid_argument("match.prefilter: the RTL board has no smoothing filter (thesis chapter 6); use the "
                                "reference model for it");
  if ((static_cast<long long>(c.width) * c.height) % 4 != 0)
    throw std::invalid_argument("video.width: width x height must be a multiple of 4 pixels (32-bit memory words)");
  if (c.fields_per_frame != 1 && c.fields_per_frame != 2)
    throw std::invalid_argument("video.fields: the field select passes field 1 (1) or every field (2)");
  if (c.algorithm.corner.n_points > c.max_points)
    throw std::invalid_argument("corner.n_points: the board's corner-list RAM holds at most " +
                                std::to_string(c.max_points) + " points");
  // The texture unit's datapath and patch (its constructor checks the same).
  if (c.texture_on_board) buildable_texture_unit_geometry(c.texture, c.width, c.height);
}

FieldSelect::FieldSelect(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
  SC_METHOD(gate);
  sensitive << vsync_i << field_i << active_i;
}

void FieldSelect::gate() {
  // field_i changes on the vsync edge (PAL source), so it already carries the new parity.
  const bool pass = every_field_ || !field_i.read();
  vsync_o.write(vsync_i.read() && pass);
  active_o.write(active_i.read() && pass);
}

Accelerator::Accelerator(const sc_core::sc_module_name& name, const AcceleratorConfig& c)
    : sc_core::sc_module(name),
      corner_detector("corner_detector", detector_params(c)),
      frame_grabber("frame_grabber", grabber_params(c)),
      frame_memory0("frame_memory0", c.sdram),
      frame_memory1("frame_memory1", c.sdram),
      reference_memory("reference_memory", c.sdram),
      memory_switch("memory_switch", switch_masters(c), kSlaves, switch_sinks(c)),
      address_generator("address_generator", ag_params(c)),
      matcher("matcher", matcher_params(c)),
      board("board", board_params(c), address_generator, matcher),
      pci("pci", pci_params(c, board.host_map().total)),
      config_(c),
      m_bus("m_", switch_masters(c)) {
  check_rtl_config(c);
  if (c.texture_on_board) {
    texture_unit = std::make_unique<TextureUnit>("texture_unit", texture_params(c));
    texture_sig = std::make_unique<BoardTextureSignals>();
  }
  const std::uint32_t initial_sel[kSlaves] = {kGrabber0, kGrabber1, kLoader};
  sel.init(kSlaves, [&](const char* n, std::size_t i) { return new sig<std::uint32_t>(n, initial_sel[i]); });

  bind_field_select();
  bind_corner_detector();
  bind_frame_grabber();
  bind_memories();
  bind_address_generator();
  bind_matcher();
  bind_board();
  bind_pci();
  if (texture_unit) bind_texture_unit();
}

void Accelerator::bind_field_select() {
  field_select.set_every_field(config_.fields_per_frame == 2);
  field_select.vsync_i(vsync_i);
  field_select.field_i(field_i);
  field_select.active_i(active_i);
  field_select.vsync_o(vsync_sel);
  field_select.active_o(active_sel);
}

void Accelerator::bind_corner_detector() {
  // Corner detector (pixel domain).
  corner_detector.clk_i(pclk_i);
  corner_detector.pixel_i(pixel_i);
  corner_detector.active_i(active_sel);
  corner_detector.hsync_i(hsync_i);
  corner_detector.vsync_i(vsync_sel);
  corner_detector.corner_valid_o(corner_valid);
  corner_detector.corner_addr_o(corner_addr);
  corner_detector.corner_p_o(corner_p);
  corner_detector.corner_last_o(corner_last);
  corner_detector.field_done_o(field_done);
  corner_detector.corner_count_o(corner_count);
}

void Accelerator::bind_frame_grabber() {
  // Frame grabber (pixel -> memory domain), its two memory ports on the switch.
  frame_grabber.pclk_i(pclk_i);
  frame_grabber.pixel_i(pixel_i);
  frame_grabber.hsync_i(hsync_i);
  frame_grabber.vsync_i(vsync_sel);
  frame_grabber.field_i(field_i);
  frame_grabber.active_i(active_sel);
  frame_grabber.mclk_i(mclk_i);
  for (int m = 0; m < FrameGrabber::kMemories; ++m) {
    const int port = m == 0 ? kGrabber0 : kGrabber1;
    frame_grabber.mem.bind(m, m_bus[port]);
  }
  frame_grabber.frame_ready_o(frame_ready);
  frame_grabber.current_buffer_o(current_buffer);
  frame_grabber.previous_buffer_o(previous_buffer);
  frame_grabber.current_valid_o(current_valid);
  frame_grabber.previous_valid_o(previous_valid);
  frame_grabber.writing_buffer_o(writing_buffer);
  frame_grabber.ready_field_o(ready_field);
}

void Accelerator::bind_memories() {
  // The three SDRAMs behind the switch.
  Sdram* memories[kSlaves] = {&frame_memory0, &frame_memory1, &reference_memory};
  for (int s = 0; s < static_cast<int>(kSlaves); ++s) {
    memories[s]->clk_i(mclk_i);
    memories[s]->bus.bind(s_bus[s]);
  }
  memory_switch.masters_side.bind(m_bus);
  memory_switch.slaves_side.bind(s_bus);
  memory_switch.sel_i(sel);
}

void Accelerator::bind_address_generator() {
  // Address generator: corner port from the board, SDRAM masters on the switch, matcher port.
  AddressGenerator& ag = address_generator;
  ag.clk_mem_i(mclk_i);
  ag.corner_valid_i(ag_corner_valid);
  ag.corner_addr_i(ag_corner_addr);
  ag.corner_last_i(ag_corner_last);
  ag.corner_ready_o(ag_corner_ready);
  ag.prediction_i(ag_prediction);
  ag.predict_i(ag_predict);
  ag.cur_mem.bind(m_bus[kAgCurrent]);
  ag.ref_mem.bind(m_bus[kAgReference]);
  ag.clk_i(fclk_i);
  ag.buf_we_o(buf_we);
  ag.buf_sel_o(buf_sel);
  ag.buf_addr_o(buf_addr);
  ag.buf_data_o(buf_data);
  ag.buf_count_o(buf_count);
  ag.start_o(start);
  ag.point_cx_o(point_cx);
  ag.point_cy_o(point_cy);
  ag.search_cx_o(search_cx);
  ag.search_cy_o(search_cy);
  ag.ready_i(match_ready);
  ag.frame_done_o(frame_done);
}

void Accelerator::bind_matcher() {
  // Matcher (fc domain).
  matcher.clk_i(fclk_i);
  matcher.rst_i(matcher_rst);
  matcher.buf_we_i(buf_we);
  matcher.buf_sel_i(buf_sel);
  matcher.buf_addr_i(buf_addr);
  matcher.buf_data_i(buf_data);
  matcher.buf_count_i(buf_count);
  matcher.start_i(start);
  matcher.point_cx_i(point_cx);
  matcher.point_cy_i(point_cy);
  matcher.search_cx_i(search_cx);
  matcher.search_cy_i(search_cy);
  matcher.ready_o(match_ready);
  matcher.busy_o(matcher_busy);
  matcher.done_o(matcher_done);
  matcher.result_valid_o(result_valid);
  matcher.result_ready_i(result_ready);
  matcher.result_cx_o(result_cx);
  matcher.result_cy_o(result_cy);
  matcher.result_rx_o(result_rx);
  matcher.result_ry_o(result_ry);
  matcher.result_score_o(result_score);
  matcher.result_found_o(result_found);
  matcher.result_kept_o(result_kept);
}

void Accelerator::bind_board() {
  board.pclk_i(pclk_i);
  board.vsync_i(vsync_sel);
  board.active_i(active_sel);
  board.corner_valid_i(corner_valid);
  board.corner_addr_i(corner_addr);
  board.corner_last_i(corner_last);
  board.field_done_i(field_done);
  board.corner_count_i(corner_count);
  board.mclk_i(mclk_i);
  board.frame_ready_i(frame_ready);
  board.current_buffer_i(current_buffer);
  board.writing_buffer_i(writing_buffer);
  board.sel_o(sel);
  board.ag_corner_valid_o(ag_corner_valid);
  board.ag_corner_addr_o(ag_corner_addr);
  board.ag_corner_last_o(ag_corner_last);
  board.ag_corner_ready_i(ag_corner_ready);
  board.ag_prediction_o(ag_prediction);
  board.ag_predict_o(ag_predict);
  board.up_mem.bind(m_bus[kUploader]);
  board.ld_mem.bind(m_bus[kLoader]);
  board.fclk_i(fclk_i);
  board.ag_start_i(start);
  board.ag_frame_done_i(frame_done);
  board.result_valid_i(result_valid);
  board.result_ready_o(result_ready);
  board.result_cx_i(result_cx);
  board.result_cy_i(result_cy);
  board.result_rx_i(result_rx);
  board.result_ry_i(result_ry);
  board.result_score_i(result_score);
  board.result_kept_i(result_kept);
  board.pci_clk_i(pci_clk_i);
  board.dma_start_o(dma_start);
  board.dma_dir_o(dma_dir);
  board.dma_host_addr_o(dma_host_addr);
  board.dma_len_o(dma_len);
  board.dma_busy_i(dma_busy);
  board.dma_done_i(dma_done);
  board.down_data_i(down_data);
  board.down_valid_i(down_valid);
  board.down_ready_o(down_ready);
  board.up_data_o(up_data);
  board.up_valid_o(up_valid);
  board.up_ready_i(up_ready);
  board.cmd_toggle_i(cmd_toggle_i);
  board.cmd_has_ref_i(cmd_has_ref_i);
  board.cmd_keep_ref_i(cmd_keep_ref_i);
  board.done_frames_o(done_frames_o);
  board.done_dropped_o(done_dropped_o);
  board.done_pairs_o(done_pairs_o);
  board.set_latency_probe([this] { return static_cast<std::uint64_t>(corner_detector.latency_cycles()); });
}

void Accelerator::bind_texture_unit() {
  // Texture unit (memory domain): streams from and to the board's memory side, its reads
  // through the switch; the board reads the address generator's predicted centres.
  TextureUnit& t = *texture_unit;
  BoardTextureSignals& s = *texture_sig;
  board.texture->bind(s);
  address_generator.predicted->point_i(s.pred_point_o);
  address_generator.predicted->px_o(s.pred_px_i);
  address_generator.predicted->py_o(s.pred_py_i);
  t.clk_i(mclk_i);
  t.in_valid_i(s.valid_o);
  t.in_ready_o(s.ready_i);
  t.in_cx_i(s.cx_o);
  t.in_cy_i(s.cy_o);
  t.in_rx_i(s.rx_o);
  t.in_ry_i(s.ry_o);
  t.in_px_i(s.px_o);
  t.in_py_i(s.py_o);
  t.in_last_i(s.last_o);
  t.in_empty_i(s.empty_o);
  t.cur_mem.bind(m_bus[kTextureCurrent]);
  t.ref_mem.bind(m_bus[kTextureReference]);
  t.out_valid_o(s.res_valid_i);
  t.out_ready_i(s.res_ready_o);
  t.out_similarity_o(s.similarity_i);
  t.out_kept_o(s.kept_i);
  t.out_outside_o(s.outside_i);
  t.out_zero_variance_o(s.zero_variance_i);
  t.out_last_o(s.res_last_i);
  t.out_empty_o(s.res_empty_i);
  t.threshold_o(s.threshold);
  board.set_texture_probes([this] { return texture_unit->compute_cycles(); },
                           [this] { return texture_unit->fetch_wait_cycles(); });
}

void Accelerator::bind_pci() {
  // PCI DMA (PCI domain).
  pci.clk_i(pci_clk_i);
  pci.start_i(dma_start);
  pci.dir_i(dma_dir);
  pci.host_addr_i(dma_host_addr);
  pci.len_i(dma_len);
  pci.busy_o(dma_busy);
  pci.done_o(dma_done);
  pci.down_data_o(down_data);
  pci.down_valid_o(down_valid);
  pci.down_ready_i(down_ready);
  pci.up_data_i(up_data);
  pci.up_valid_i(up_valid);
  pci.up_ready_o(up_ready);
}

}  // namespace uwme::rtl
