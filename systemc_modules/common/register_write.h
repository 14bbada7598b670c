#pragma once
// Output registers written to their signals only when the value changes.
//
// A clocked process loads its output registers at every edge it runs, as the hardware's
// registers load on every clock. sc_signal::write() of the value the signal already
// holds requests no update and notifies no event, so such a write can be left out:
// nothing a reader, a process or a waveform sees changes, and the call's cost (the
// writer-policy check of every write) is saved. Exact when the process is the signal's
// only writer and writes it at most once per run: then no write of its own is pending
// when it compares (its writes take effect in the update phase after each run).
namespace uwme::rtl {

// port: an sc_out / sc_inout port or an sc_signal the caller alone writes.
template <class Port, class T>
inline void write_if_changed(Port& port, const T& value) {
  if (!(port.read() == value)) port.write(value);
}

}  // namespace uwme::rtl
