#pragma once
// Configuration → the parameter structs of the reference model and the host software.
#include <nlohmann/json.hpp>

#include "app/config.h"
#include "host_model/host_software.h"
#include "reference_model/accelerator.h"
#include "reference_model/resources.h"
#include "reference_model/loop_schedule.h"
#include "reference_model/texture_unit.h"
#include "reference_model/timing.h"

namespace uwme::app {

AcceleratorParams accelerator_params(const Config& cfg);
host::HostParams host_params(const Config& cfg);
// The board's texture unit (partition.texture = board): the host's texture keys, the
// window check's (match.corr_window, host.window_margin).
TextureUnitParams texture_unit_params(const Config& cfg);
bool texture_on_board(const Config& cfg);
// Frame-independent part of the timing inputs (sizes, clocks, windows).
timing::FrameTimingInputs timing_inputs(const Config& cfg);
// The closed loop's clocks and camera timing for the reference model's schedule.
timing::LoopParams loop_params(const Config& cfg);
// The period of the images the accelerator processes, µs: 1e6 / (video.fps ·
// video.fields), 40 ms for PAL with one field per frame, 20 ms with every field. The
// real-time budget and deadlines use it (docs/timing.md).
double image_period_us(const Config& cfg);
// The resource model's inputs (docs/resources.md), on the thesis' EP1S25.
ResourceInputs resource_inputs(const Config& cfg);
// report.json "timing_closure" (docs/resources.md, "Timing closure"): per checked block
// its configured clock, the model's maximum and whether it is met, and `met` overall;
// {"error": …} for a configuration outside the modelled design. (app/timing_closure.cpp)
nlohmann::json timing_closure_json(const Config& cfg);

}  // namespace uwme::app
