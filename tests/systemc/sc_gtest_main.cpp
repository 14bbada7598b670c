// The main of every SystemC test executable: main -> sc_elab_and_sim -> sc_main ->
// RUN_ALL_TESTS. SystemC elaborates once per process, so each executable holds one
// simulating test (plus any number of non-simulating ones).
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <systemc>

namespace {

// Turns SystemC errors into test failures. The report's own actions still run,
// except that a fatal throws (gtest reports the exception) instead of aborting
// the process, so the failure is attributed to the test that caused it.
void report_to_gtest(const sc_core::sc_report& report, const sc_core::sc_actions& actions) {
  sc_core::sc_actions todo = actions;
  if (report.get_severity() >= sc_core::SC_ERROR) {
    const char* file = report.get_file_name();
    std::ostringstream where;
    if (file != nullptr && std::strlen(file) > 0) where << " (" << file << ":" << report.get_line_number() << ")";
    ADD_FAILURE() << "SystemC " << (report.get_severity() == sc_core::SC_FATAL ? "fatal" : "error") << ": "
                  << report.get_msg_type() << ": " << report.get_msg() << where.str();
    if (todo & sc_core::SC_ABORT) todo = (todo & ~sc_core::SC_ABORT) | sc_core::SC_THROW;
  }
  sc_core::sc_report_handler::default_handler(report, todo);
}

}  // namespace

int sc_main(int /*argc*/, char* /*argv*/[]) {
  sc_core::sc_report_handler::set_handler(report_to_gtest);
  return RUN_ALL_TESTS();
}

int main(int argc, char* argv[]) {
  ::testing::InitGoogleTest(&argc, argv);  // consumes the --gtest_* options
  return sc_core::sc_elab_and_sim(argc, argv);
}
