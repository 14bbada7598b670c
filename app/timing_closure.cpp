// report.json's "timing_closure" block from the configuration and the reference model's
// clock limits (reference_model/timing_closure.h, docs/resources.md "Timing closure").
#include <stdexcept>

#include "app/params.h"
#include "reference_model/timing_closure.h"

namespace uwme::app {

nlohmann::json timing_closure_json(const Config& cfg) {
  try {
    const ClockLimits limits = clock_limits(resource_inputs(cfg));
    ConfiguredClocks clocks;
    clocks.pixel_clock_mhz = cfg.get_double("video.pixel_clock_mhz");
    clocks.match_clock_mhz = cfg.get_double("match.clock_mhz");
    clocks.memory_clock_mhz = cfg.get_double("memory.clock_mhz");
    const TimingClosure t = check_timing_closure(limits, clocks);
    const auto block = [](const BlockClosure& b, const BlockClockLimit& l) {
      return nlohmann::json{
          {"clock_mhz", b.clock_mhz}, {"max_mhz", b.max_mhz}, {"met", b.met}, {"critical_path", l.critical_path}};
    };
    nlohmann::json out = {{"corner_detector", block(t.corner_detector, limits.corner_detector)},
                          {"matcher", block(t.matcher, limits.matcher)},
                          {"met", t.met},
                          // No maximum in the thesis for these clocks (the SDRAM controller's,
                          // the PCI core's): not checked.
                          {"not_checked", nlohmann::json::array({"memory.clock_mhz", "pci.clock_mhz"})}};
    // The texture unit on the board runs on the memory clock (docs/resources.md).
    if (limits.texture_on_board) out["texture_unit"] = block(t.texture_unit, limits.texture_unit);
    return out;
  } catch (const std::invalid_argument& e) {
    return {{"error", e.what()}};
  }
}

}  // namespace uwme::app
