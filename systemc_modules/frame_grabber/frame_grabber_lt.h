#pragma once
// Loosely-timed view of the frame grabber (thesis 6.2.6; RTL view frame_grabber.h), the
// board's target of the camera's video lines (common/video_line_lt.h):
//   video    field k goes into frame memory k mod 2 (double buffering: frame k is matched
//            while k + 1 is captured), one b_transport per line on mem0 / mem1; its time
//            is hidden behind the RTL's FIFO, so it annotates nothing. A memory is held
//            from its field's first line until the board controller releases it (the
//            image is up, or the frame dropped): a field whose memory frame k − 2 still
//            holds is not stored, and the board drops it, as in the RTL.
//   detector every line goes on to the corner detector, stored or not (the RTL's field
//            select feeds both blocks the same pixels).
//   status   the board controller hears of each field's first and last line (FieldLt).
//   control  a write to address m releases frame memory m (the board controller).
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "systemc_modules/board_protocol/board_protocol.h"
#include "systemc_modules/common/lt_transport.h"
#include "systemc_modules/frame_grabber/frame_grabber.h"

namespace uwme::tlmv {

// A field as the grabber reports it: at its first line (complete = false), at its last.
struct FieldLt : Message<FieldLt> {
  int image = 0;
  int memory = 0;               // the frame memory it goes into, image mod 2
  bool stored = false;          // false: that memory was held, the field is not stored
  bool complete = false;
  sc_core::sc_time vsync;       // when the field's vsync was sampled
  sc_core::sc_time last_pixel;  // (complete) its last pixel
};

class FrameGrabberLt : public sc_core::sc_module {
 public:
  static constexpr int kMemories = rtl::FrameGrabber::kMemories;  // the RTL's two frame memories
  static_assert(kMemories == board::kFrameMemories, "the board protocol's reservations cover every frame memory");

  tlm_utils::simple_target_socket<FrameGrabberLt> video{"video"}, control{"control"};
  tlm_utils::simple_initiator_socket<FrameGrabberLt> mem0{"mem0"}, mem1{"mem1"}, detector{"detector"},
      status{"status"};

  FrameGrabberLt(const sc_core::sc_module_name& name, int width, int height);

  bool held(int memory) const { return memories_.held(memory); }

 private:
  void video_line(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void release(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);

  int width_ = 0, height_ = 0;
  int capturing_ = -1;                 // image being written, -1: none
  FieldLt field_;                      // the field being captured
  board::FrameMemoryReservations memories_;  // held from a stored field's start until its image is up
};

}  // namespace uwme::tlmv
