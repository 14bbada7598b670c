#pragma once
// Why the board drops a frame, and which reason it reports when several faults meet: the
// loop's rules, SystemC-free, so that the reference model's schedule (loop_schedule.h)
// and both views of the board (systemc_modules/board_protocol) decide alike.
#include <string>

namespace uwme {

// Why the board reports a frame dropped (done_dropped_o): it drops a field rather than
// stall the camera (thesis fig. 6.15: one frame after another through the blocks).
enum class DropReason {
  none,
  frame_memory_busy,  // the field's frame memory still held by frame k − 2 (accelerator behind)
  corner_list_full,   // no free corner-list RAM bank when the list was read out
  field_incomplete,   // the grabber did not complete the field (video timing)
  video_timing,       // the corner detector found the field broken (detail: what and where)
};

// What happened to one field on its way in, in the order the board learns it.
struct FieldFate {
  bool timing_broken = false;  // the corner detector found its video timing broken
  bool completed = true;       // the grabber completed the field (into some memory)
  bool memory_free = true;     // ... and found that memory free
  bool list_bank_free = true;  // its corner list found a free bank
};
// The one reason a dropped field is reported with (none: not dropped). The first fault
// wins: broken timing, then an incomplete field, then a busy memory, then a full list RAM.
DropReason drop_reason(const FieldFate& fate);

// The reason's words as the status reports them (frames.csv, report.json): no comma.
// `detail` is the video-timing fault, e.g. "short line at row 144" (describe_field_status
// in corner_detector.h); the other reasons take none. none is "".
std::string drop_reason_text(DropReason reason, const std::string& detail = {});
// The reason's name as report.json counts it (realtime.dropped_by_reason): the
// enumerator's, "frame_memory_busy", …; and the reason a drop_reason_text() is of (none
// for any other text).
const char* drop_reason_name(DropReason reason);
DropReason drop_reason_of_text(const std::string& text);

}  // namespace uwme
