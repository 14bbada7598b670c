#pragma once
// The board's ports to the texture unit (partition.texture = board; thesis 4.4 in
// hardware): memory domain, the master side of the unit's pair input stream and the
// slave side of its result stream (texture_unit/texture_unit.h: a transfer at an edge
// where valid and ready are 1), and the address generator's predicted-centre read port
// (address_generator.h, "Predicted centres"). BoardTexturePorts are the memory side's
// (and the board wrapper's) ports, BoardTextureSignals the accelerator's signals between
// board, unit and address generator; both have the same member names so that one bind()
// serves port-to-port and port-to-signal binding. They exist only with the unit.
#include <cstdint>

#include <systemc>

#include "systemc_modules/board_controller/cdc.h"
#include "systemc_modules/board_protocol/pair_record.h"

namespace uwme::rtl {

// The texture-word RAM: the unit's decision per pair record, in record order; written in
// the memory domain during the texture phase, read by the PCI domain after the results
// toggle (quasi-static, as the pair RAM).
using TextureRam = DualClockRam<PairTextureWord>;

struct BoardTexturePorts {
  // Pair input stream (board -> unit).
  sc_core::sc_out<bool> valid_o{"tx_valid_o"};
  sc_core::sc_in<bool> ready_i{"tx_ready_i"};
  sc_core::sc_out<std::uint32_t> cx_o{"tx_cx_o"}, cy_o{"tx_cy_o"}, rx_o{"tx_rx_o"}, ry_o{"tx_ry_o"};
  sc_core::sc_out<std::int32_t> px_o{"tx_px_o"}, py_o{"tx_py_o"};  // the unclamped predicted centre
  sc_core::sc_out<bool> last_o{"tx_last_o"}, empty_o{"tx_empty_o"};
  // Result stream (unit -> board).
  sc_core::sc_in<bool> res_valid_i{"tx_res_valid_i"};
  sc_core::sc_out<bool> res_ready_o{"tx_res_ready_o"};
  sc_core::sc_in<std::int32_t> similarity_i{"tx_similarity_i"};
  sc_core::sc_in<bool> kept_i{"tx_kept_i"}, outside_i{"tx_outside_i"}, zero_variance_i{"tx_zero_variance_i"},
      res_last_i{"tx_res_last_i"}, res_empty_i{"tx_res_empty_i"};
  // The address generator's predicted-centre register file, read by a record's point index.
  sc_core::sc_out<std::uint32_t> pred_point_o{"pred_point_o"};
  sc_core::sc_in<std::int32_t> pred_px_i{"pred_px_i"}, pred_py_i{"pred_py_i"};

  // To the same members of another BoardTexturePorts (the parent's) or of BoardTextureSignals.
  template <class B>
  void bind(B& b) {
    valid_o(b.valid_o);
    ready_i(b.ready_i);
    cx_o(b.cx_o);
    cy_o(b.cy_o);
    rx_o(b.rx_o);
    ry_o(b.ry_o);
    px_o(b.px_o);
    py_o(b.py_o);
    last_o(b.last_o);
    empty_o(b.empty_o);
    res_valid_i(b.res_valid_i);
    res_ready_o(b.res_ready_o);
    similarity_i(b.similarity_i);
    kept_i(b.kept_i);
    outside_i(b.outside_i);
    zero_variance_i(b.zero_variance_i);
    res_last_i(b.res_last_i);
    res_empty_i(b.res_empty_i);
    pred_point_o(b.pred_point_o);
    pred_px_i(b.pred_px_i);
    pred_py_i(b.pred_py_i);
  }
};

struct BoardTextureSignals {
  template <class T>
  using sig = sc_core::sc_signal<T>;
  sig<bool> valid_o{"tx_valid"}, ready_i{"tx_ready"};
  sig<std::uint32_t> cx_o{"tx_cx"}, cy_o{"tx_cy"}, rx_o{"tx_rx"}, ry_o{"tx_ry"};
  sig<std::int32_t> px_o{"tx_px"}, py_o{"tx_py"};
  sig<bool> last_o{"tx_last"}, empty_o{"tx_empty"};
  sig<bool> res_valid_i{"tx_res_valid"}, res_ready_o{"tx_res_ready"};
  sig<std::int32_t> similarity_i{"tx_similarity"};
  sig<bool> kept_i{"tx_kept"}, outside_i{"tx_outside"}, zero_variance_i{"tx_zero_variance"}, res_last_i{"tx_res_last"},
      res_empty_i{"tx_res_empty"};
  sig<std::int32_t> threshold{"tx_threshold"};  // the unit's threshold_o (traced, not read by the board)
  sig<std::uint32_t> pred_point_o{"pred_point"};
  sig<std::int32_t> pred_px_i{"pred_px"}, pred_py_i{"pred_py"};
};

}  // namespace uwme::rtl
