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

}  // namespace uwme
