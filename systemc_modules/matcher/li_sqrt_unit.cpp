#include "systemc_modules/matcher/li_sqrt_unit.h"

#include <string>

namespace uwme::rtl {

LiSqrtUnit::LiSqrtUnit(const sc_core::sc_module_name& name, const LiSqrtParams& params)
    : sc_core::sc_module(name), bits_(params.result_bits), stage_(static_cast<std::size_t>(params.result_bits)) {
  if (bits_ < 1 || bits_ > 32) SC_REPORT_FATAL("uwme/rtl/li_sqrt", "result_bits must be 1..32");
  SC_METHOD(on_clock);
  sensitive << clk_i.pos();
  dont_initialize();
}

void LiSqrtUnit::on_clock() {
  const bool in_valid = in_valid_i.read();
  if (tokens_ == 0 && !in_valid) return;  // idle: nothing to shift
  for (int s = bits_ - 1; s >= 1; --s) {
    Stage& dst = stage_[static_cast<std::size_t>(s)];
    const Stage& src = stage_[static_cast<std::size_t>(s - 1)];
    if (dst.valid) --tokens_;
    dst.valid = src.valid;
    if (src.valid) {
      dst.token = src.token;
      li_sqrt_stage(dst.token, bits_ - 1 - s);
      ++tokens_;
    }
  }
  Stage& first = stage_[0];
  if (first.valid) --tokens_;
  first.valid = in_valid;
  if (in_valid) {
    const std::uint64_t d = radicand_i.read();
    if (bits_ < 32 && (d >> (2 * bits_)) != 0)
      SC_REPORT_ERROR("uwme/rtl/li_sqrt", "radicand wider than 2·result_bits");
    first.token = LiSqrtToken{d, 0, 0};  // Q = 0, R = 0 (step 1)
    li_sqrt_stage(first.token, bits_ - 1);
    ++tokens_;
  }
  const Stage& out = stage_[static_cast<std::size_t>(bits_ - 1)];
  out_valid_o.write(out.valid);
  if (out.valid) root_o.write(out.token.root);
}

void LiSqrtUnit::trace(sc_core::sc_trace_file* tf) const {
  const std::string n = name();
  sc_core::sc_trace(tf, clk_i, n + ".clk_i");
  sc_core::sc_trace(tf, in_valid_i, n + ".in_valid_i");
  sc_core::sc_trace(tf, radicand_i, n + ".radicand_i");
  sc_core::sc_trace(tf, out_valid_o, n + ".out_valid_o");
  sc_core::sc_trace(tf, root_o, n + ".root_o");
  sc_core::sc_trace(tf, tokens_, n + ".tokens");
}

}  // namespace uwme::rtl
