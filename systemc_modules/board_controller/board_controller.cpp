// Board controller: the wrapper of the four clock-domain modules (board_controller.h).
#include "systemc_modules/board_controller/board_controller.h"

#include <stdexcept>

namespace uwme::rtl {

BoardParams BoardController::checked(const BoardParams& params) {
  if (params.width < 8 || params.height < 8 || params.max_points < 1 || params.max_points > 1024)
    throw std::invalid_argument("BoardController: image of at least 8x8, 1..1024 points (10-bit point index)");
  if (static_cast<std::uint32_t>(params.width) * static_cast<std::uint32_t>(params.height) % 4 != 0)
    throw std::invalid_argument("BoardController: W*H must be a multiple of 4 (whole words)");
  return params;
}

BoardController::BoardController(const sc_core::sc_module_name& name, const BoardParams& params,
                                 const AddressGenerator& ag, const Matcher& matcher)
    : sc_core::sc_module(name),
      params_(checked(params)),
      host_map_(params_.width, params_.height, params_.max_points, params_.texture_on_board),
      list_ram_(2 * static_cast<std::size_t>(params_.max_points)),
      pair_ram_(static_cast<std::size_t>(params_.max_points)),
      texture_ram_(params_.texture_on_board ? static_cast<std::size_t>(params_.max_points) : 0),
      down_fifo_(params_.fifo_depth),
      up_fifo_(params_.fifo_depth),
      pixel_side("pixel_side", params_.max_points, list_ram_, log_),
      memory_side("memory_side", params_, {list_ram_, down_fifo_, up_fifo_, log_, pair_ram_, texture_ram_}, ag, matcher),
      matcher_side("matcher_side", pair_ram_, log_),
      pci_side("pci_side", params_, host_map_, {pair_ram_, texture_ram_, down_fifo_, up_fifo_, log_}) {
  if (params_.texture_on_board) texture = std::make_unique<BoardTexturePorts>();
  bind_pixel_side();
  bind_memory_side();
  bind_matcher_side();
  bind_pci_side();
}

void BoardController::bind_pixel_side() {
  BoardPixelSide& p = pixel_side;
  p.pclk_i(pclk_i);
  p.vsync_i(vsync_i);
  p.active_i(active_i);
  p.corner_valid_i(corner_valid_i);
  p.corner_addr_i(corner_addr_i);
  p.corner_last_i(corner_last_i);
  p.field_done_i(field_done_i);
  p.corner_count_i(corner_count_i);
  p.list_toggle_o(list_toggle);
  p.list_bank_o(list_bank);
  p.list_frame_o(list_frame);
  p.list_count_o(list_count);
  p.list_lost_o(list_lost);
  p.list_status_o(list_status);
  p.list_released_gray_i(list_released_gray);
  p.retract_toggle_o(retract_toggle);
  p.retract_frame_o(retract_frame);
  p.retract_status_o(retract_status);
}

void BoardController::bind_memory_side() {
  BoardMemorySide& m = memory_side;
  m.mclk_i(mclk_i);
  m.frame_ready_i(frame_ready_i);
  m.current_buffer_i(current_buffer_i);
  m.writing_buffer_i(writing_buffer_i);
  m.sel_o(sel_o);
  m.ag_corner_valid_o(ag_corner_valid_o);
  m.ag_corner_addr_o(ag_corner_addr_o);
  m.ag_corner_last_o(ag_corner_last_o);
  m.ag_corner_ready_i(ag_corner_ready_i);
  m.ag_prediction_o(ag_prediction_o);
  m.ag_predict_o(ag_predict_o);
  m.up_mem.bind(up_mem);
  m.ld_mem.bind(ld_mem);
  m.list_toggle_i(list_toggle);
  m.list_bank_i(list_bank);
  m.list_frame_i(list_frame);
  m.list_count_i(list_count);
  m.list_lost_i(list_lost);
  m.list_status_i(list_status);
  m.list_released_gray_o(list_released_gray);
  m.match_toggle_i(match_toggle);
  m.match_pairs_i(match_pairs);
  m.ref_toggle_i(ref_toggle);
  m.ref_has_ref_i(ref_has_ref);
  m.ref_keep_i(ref_keep);
  m.prediction_i(prediction);
  m.image_toggle_i(image_toggle);
  m.down_wptr_gray_i(down_wptr_gray);
  m.up_rptr_gray_i(up_rptr_gray);
  m.down_bursts_gray_i(down_bursts_gray);
  m.up_bursts_gray_i(up_bursts_gray);
  m.results_toggle_o(results_toggle);
  m.result_frame_o(result_frame);
  m.result_dropped_o(result_dropped);
  m.result_pairs_o(result_pairs);
  m.down_rptr_gray_o(down_rptr_gray);
  m.up_wptr_gray_o(up_wptr_gray);
  if (texture) m.texture->bind(*texture);
}

void BoardController::bind_matcher_side() {
  BoardMatcherSide& f = matcher_side;
  f.fclk_i(fclk_i);
  f.ag_start_i(ag_start_i);
  f.ag_frame_done_i(ag_frame_done_i);
  f.result_valid_i(result_valid_i);
  f.result_ready_o(result_ready_o);
  f.result_cx_i(result_cx_i);
  f.result_cy_i(result_cy_i);
  f.result_rx_i(result_rx_i);
  f.result_ry_i(result_ry_i);
  f.result_score_i(result_score_i);
  f.result_kept_i(result_kept_i);
  f.match_toggle_o(match_toggle);
  f.match_pairs_o(match_pairs);
}

void BoardController::bind_pci_side() {
  BoardPciSide& p = pci_side;
  p.pci_clk_i(pci_clk_i);
  p.dma_start_o(dma_start_o);
  p.dma_dir_o(dma_dir_o);
  p.dma_host_addr_o(dma_host_addr_o);
  p.dma_len_o(dma_len_o);
  p.dma_busy_i(dma_busy_i);
  p.dma_done_i(dma_done_i);
  p.down_data_i(down_data_i);
  p.down_valid_i(down_valid_i);
  p.down_ready_o(down_ready_o);
  p.up_data_o(up_data_o);
  p.up_valid_o(up_valid_o);
  p.up_ready_i(up_ready_i);
  p.cmd_toggle_i(cmd_toggle_i);
  p.cmd_has_ref_i(cmd_has_ref_i);
  p.cmd_keep_ref_i(cmd_keep_ref_i);
  p.done_frames_o(done_frames_o);
  p.done_dropped_o(done_dropped_o);
  p.done_pairs_o(done_pairs_o);
  p.ref_toggle_o(ref_toggle);
  p.ref_has_ref_o(ref_has_ref);
  p.ref_keep_o(ref_keep);
  p.prediction_o(prediction);
  p.image_toggle_o(image_toggle);
  p.down_wptr_gray_o(down_wptr_gray);
  p.up_rptr_gray_o(up_rptr_gray);
  p.down_bursts_gray_o(down_bursts_gray);
  p.up_bursts_gray_o(up_bursts_gray);
  p.results_toggle_i(results_toggle);
  p.result_frame_i(result_frame);
  p.result_dropped_i(result_dropped);
  p.result_pairs_i(result_pairs);
  p.down_rptr_gray_i(down_rptr_gray);
  p.up_wptr_gray_i(up_wptr_gray);
  p.retract_toggle_i(retract_toggle);
  p.retract_frame_i(retract_frame);
  p.retract_status_i(retract_status);
}

}  // namespace uwme::rtl
