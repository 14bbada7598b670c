#pragma once
// What every loosely-timed block does with its TLM-2.0 sockets, written once (docs/tlm.md):
// a clock's period, one b_transport of a block of bytes, one message of a block's own
// protocol (no bytes, its content in an extension), and the DMI pointer to a whole
// memory. A response error is an SC_ERROR naming the initiator's socket.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <systemc>
#include <tlm>

namespace uwme::tlmv {

inline sc_core::sc_time period_of(double hz) { return sc_core::sc_time(1.0 / hz, sc_core::SC_SEC); }

namespace detail {
template <class Socket>
void check_response(Socket& socket, const tlm::tlm_generic_payload& trans) {
  if (trans.is_response_error())
    SC_REPORT_ERROR("uwme/tlm", (std::string(socket.name()) + ": " + trans.get_response_string()).c_str());
}
}  // namespace detail

// Passes `trans` on through `socket` (e.g. a target forwarding its transaction).
template <class Socket>
void transport(Socket& socket, tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(trans, delay);
  detail::check_response(socket, trans);
}

// `len` bytes at `addr`: written from `data` (TLM_WRITE_COMMAND) or read into it.
template <class Socket>
void transport(Socket& socket, tlm::tlm_command cmd, std::uint64_t addr, std::uint8_t* data, std::size_t len,
               sc_core::sc_time& delay) {
  tlm::tlm_generic_payload trans;
  trans.set_command(cmd);
  trans.set_address(addr);
  trans.set_data_ptr(data);
  trans.set_data_length(static_cast<unsigned int>(len));
  trans.set_streaming_width(static_cast<unsigned int>(len));
  transport(socket, trans, delay);
}

// A message of a block's protocol: a write without bytes carrying `ext` (the target
// reads it and may fill in its answer). The payload never owns the extension.
template <class Socket, class Extension>
void send(Socket& socket, Extension& ext, sc_core::sc_time& delay, std::uint64_t addr = 0) {
  tlm::tlm_generic_payload trans;
  trans.set_command(tlm::TLM_WRITE_COMMAND);
  trans.set_address(addr);
  trans.set_data_length(0);
  trans.set_streaming_width(0);
  trans.set_extension(&ext);
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  socket->b_transport(trans, delay);
  trans.clear_extension(&ext);
  detail::check_response(socket, trans);
}

// The extension a message target expects, or nullptr after marking `trans` an error.
template <class Extension>
Extension* message(tlm::tlm_generic_payload& trans) {
  auto* ext = trans.get_extension<Extension>();
  trans.set_response_status(ext != nullptr ? tlm::TLM_OK_RESPONSE : tlm::TLM_GENERIC_ERROR_RESPONSE);
  return ext;
}

// The blocks that read or write whole frames use DMI to the memory behind `socket`.
template <class Socket>
std::uint8_t* dmi_pointer(Socket& socket) {
  tlm::tlm_generic_payload trans;
  trans.set_address(0);
  trans.set_command(tlm::TLM_READ_COMMAND);
  tlm::tlm_dmi dmi;
  if (!socket->get_direct_mem_ptr(trans, dmi) || !dmi.is_read_write_allowed())
    throw std::logic_error(std::string(socket.name()) + ": the memory refused DMI");
  return dmi.get_dmi_ptr();
}

// A TLM extension's clone and copy, for the plain structs the blocks exchange.
template <class T>
struct Message : tlm::tlm_extension<T> {
  tlm::tlm_extension_base* clone() const override { return new T(static_cast<const T&>(*this)); }
  void copy_from(const tlm::tlm_extension_base& other) override { static_cast<T&>(*this) = static_cast<const T&>(other); }
};

}  // namespace uwme::tlmv
