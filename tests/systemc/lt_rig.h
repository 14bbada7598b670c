#pragma once
// What the unit tests of the loosely-timed blocks (systemc_modules/*/*_lt.h) put around
// the block under test: an initiator to drive a target socket, a target that keeps every
// message of one kind (optionally answering it), and a target that keeps every write.
#include <cstdint>
#include <functional>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "systemc_modules/common/lt_transport.h"
#include "systemc_modules/common/video_line_lt.h"

namespace uwme::tlmv::test {

struct Initiator : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Initiator> socket{"socket"};
  explicit Initiator(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {}
};

template <class Extension>
struct Recorder : sc_core::sc_module {
  tlm_utils::simple_target_socket<Recorder> socket{"socket"};
  std::vector<Extension> got;
  std::vector<sc_core::sc_time> at;          // each one's time (kernel time + delay)
  std::function<void(Extension&)> answer;    // fills in the target's part, may wait

  explicit Recorder(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    socket.register_b_transport(this, &Recorder::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
    Extension* e = message<Extension>(trans);
    if (e == nullptr) return;
    at.push_back(sc_core::sc_time_stamp() + delay);
    if (answer) answer(*e);
    got.push_back(*e);
  }
};

struct Write {
  std::uint64_t addr = 0;
  std::vector<std::uint8_t> bytes;
};

struct WriteSink : sc_core::sc_module {
  tlm_utils::simple_target_socket<WriteSink> socket{"socket"};
  std::vector<Write> writes;

  explicit WriteSink(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    socket.register_b_transport(this, &WriteSink::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time&) {
    const std::uint8_t* p = trans.get_data_ptr();
    writes.push_back({trans.get_address(), std::vector<std::uint8_t>(p, p + trans.get_data_length())});
    trans.set_response_status(trans.is_write() ? tlm::TLM_OK_RESPONSE : tlm::TLM_COMMAND_ERROR_RESPONSE);
  }
};

// One video line of `width` bytes (common/video_line_lt.h) from `camera`: its response.
inline tlm::tlm_response_status send_line(Initiator& camera, VideoLineExtension& line, std::uint8_t* data, int width,
                                          sc_core::sc_time& delay) {
  tlm::tlm_generic_payload trans;
  trans.set_command(tlm::TLM_WRITE_COMMAND);
  trans.set_address(static_cast<std::uint64_t>(line.row) * static_cast<std::uint64_t>(width));
  trans.set_data_ptr(data);
  trans.set_data_length(static_cast<unsigned int>(width));
  trans.set_streaming_width(static_cast<unsigned int>(width));
  trans.set_extension(&line);
  camera.socket->b_transport(trans, delay);
  trans.clear_extension(&line);
  return trans.get_response_status();
}

}  // namespace uwme::tlmv::test
