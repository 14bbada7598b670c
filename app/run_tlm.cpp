#include "app/run_tlm.h"

#include <systemc>

#include "app/chip_run.h"
#include "testbench/chip_testbench_lt.h"

namespace uwme::app {

namespace {

void check_tlm(const Config& cfg, const RunOptions&) {
  check_chip_config(cfg, [](const tb::ChipTestbenchConfig& chip) {
    tlmv::check_tlm_config(tb::accelerator_lt_config(chip, sc_core::SC_ZERO_TIME));
  });
}

}  // namespace

void register_tlm_model() {
  ModelRunner m;
  m.check = check_tlm;
  m.run = [](const Config& cfg, const RunOptions& options, FrameSource& source, RunSession& session,
             std::string& error, nlohmann::json& stages, nlohmann::json& extra) {
    if (sc_core::sc_get_status() != sc_core::SC_ELABORATION || sc_core::sc_get_curr_simcontext()->elaboration_done())
      throw std::logic_error("the TLM model elaborates once per process");
    ChipRun run(cfg, options, source, session, error);
    const sc_core::sc_time quantum(cfg.get_double("sim.quantum_us"), sc_core::SC_US);
    tb::ChipTestbenchLt bench("tb", run.chip(), quantum, run.next_frame(), run.frame_done());
    run.simulate("TLM", bench.error());

    const tlmv::AcceleratorLt& acc = bench.accelerator;
    stages = run.stages(acc.monitors(), acc.corner_latency_cycles(),
                        "TLM-2.0 loosely timed (reference kernels, RTL cycle behaviour annotated)");
    nlohmann::json memories = nlohmann::json::object();
    for (const tlmv::SdramLt* mem : {&acc.frame_memory0, &acc.frame_memory1, &acc.reference_memory})
      memories[std::string(mem->basename())] = {{"requests", mem->requests()},
                                                {"words_read", mem->words_read()},
                                                {"words_written", mem->words_written()},
                                                {"row_hits", mem->row_hits()},
                                                {"row_misses", mem->row_misses()},
                                                {"row_empties", mem->row_empties()}};
    extra["memory"] = memories;
    run.write_schedule(acc.monitors(), bench.host_intervals());
    extra["sim"] = {{"simulated_us", sc_core::sc_time_stamp().to_seconds() * 1e6},
                    {"quantum_us", quantum.to_seconds() * 1e6},
                    {"video_transactions", bench.video.transactions()},
                    {"pci_transfers", acc.pci.transfers()},
                    {"quantum_syncs", acc.syncs()}};
    return run.status();
  };
  register_model("tlm", m);
}

}  // namespace uwme::app
