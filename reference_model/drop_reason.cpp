#include "reference_model/drop_reason.h"

namespace uwme {

DropReason drop_reason(const FieldFate& fate) {
  if (fate.timing_broken) return DropReason::video_timing;
  if (!fate.completed) return DropReason::field_incomplete;
  if (!fate.memory_free) return DropReason::frame_memory_busy;
  if (!fate.list_bank_free) return DropReason::corner_list_full;
  return DropReason::none;
}

std::string drop_reason_text(DropReason reason, const std::string& detail) {
  switch (reason) {
    case DropReason::none: return "";
    case DropReason::frame_memory_busy: return "frame memory still in use (accelerator behind)";
    case DropReason::corner_list_full: return "corner-list RAM full (accelerator behind)";
    case DropReason::field_incomplete: return "field not completely stored (video timing)";
    case DropReason::video_timing: return "video timing (" + detail + ")";
  }
  return "";
}

const char* drop_reason_name(DropReason reason) {
  switch (reason) {
    case DropReason::none: return "none";
    case DropReason::frame_memory_busy: return "frame_memory_busy";
    case DropReason::corner_list_full: return "corner_list_full";
    case DropReason::field_incomplete: return "field_incomplete";
    case DropReason::video_timing: return "video_timing";
  }
  return "none";
}

DropReason drop_reason_of_text(const std::string& text) {
  for (const DropReason r : {DropReason::frame_memory_busy, DropReason::corner_list_full, DropReason::field_incomplete})
    if (text == drop_reason_text(r)) return r;
  const std::string timing = drop_reason_text(DropReason::video_timing);  // "video timing ()"
  if (text.rfind(timing.substr(0, timing.size() - 1), 0) == 0) return DropReason::video_timing;
  return DropReason::none;
}

}  // namespace uwme
