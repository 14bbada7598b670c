# The pixel line of the video interface with rows posted by the source
# (video_sample_signal.h): the corner detector catches up a row instead of running on
# every pixel clock.
add_library(uwme_rtl_video_line STATIC video_sample_signal.cpp)
target_link_libraries(uwme_rtl_video_line PUBLIC uwme_systemc_common)

# Tracing helpers shared by the RTL view (docs/tracing.md): the windowed VCD file, the
# generic port/signal tracer with its scope filter, and GTKWave save files.
add_library(uwme_sc_tracing STATIC tracing.cpp)
target_link_libraries(uwme_sc_tracing PUBLIC uwme_systemc_common)

# WindowedVcd derives from SystemC's vcd_trace_file, so it must see the class layout the
# library was built with. SystemC 2.3.4 built with CMake (scripts/build_systemc.sh)
# defines SC_ENABLE_SIMULATION_PHASE_CALLBACKS_TRACING privately, which makes
# sc_trace_file_base also derive from sc_object; its installed headers do not say so,
# and a subclass compiled without the macro is too small (heap corruption at the first
# trace file). Autotools builds (Debian's libsystemc) default to the macro off. Detect
# it: with the macro, a subclass's vtable refers to
# sc_trace_file_base::simulation_phase_callback, which links only if the library has it.
# Not cached, so that another SystemC is checked again (one small compile per configure).
get_target_property(_uwme_sc_libs uwme_systemc INTERFACE_LINK_LIBRARIES)
include(CheckCXXSourceCompiles)
unset(UWME_SC_PHASE_CALLBACKS_TRACING CACHE)
set(CMAKE_REQUIRED_LIBRARIES ${_uwme_sc_libs})
set(CMAKE_REQUIRED_DEFINITIONS -DSC_ENABLE_SIMULATION_PHASE_CALLBACKS_TRACING)
set(CMAKE_REQUIRED_QUIET ON)
check_cxx_source_compiles([[
#include <systemc>
#include "sysc/tracing/sc_vcd_trace.h"
struct Probe : sc_core::vcd_trace_file { Probe() : sc_core::vcd_trace_file("probe") {} };
int sc_main(int, char**) { return 0; }
int main(int argc, char**) { if (argc > 99) delete new Probe(); return 0; }
]] UWME_SC_PHASE_CALLBACKS_TRACING)
unset(CMAKE_REQUIRED_LIBRARIES)
unset(CMAKE_REQUIRED_DEFINITIONS)
unset(CMAKE_REQUIRED_QUIET)
if(UWME_SC_PHASE_CALLBACKS_TRACING)
  # PUBLIC: every file that includes tracing.h must agree on the layout.
  target_compile_definitions(uwme_sc_tracing PUBLIC SC_ENABLE_SIMULATION_PHASE_CALLBACKS_TRACING)
endif()
message(STATUS "SystemC tracing through phase callbacks: ${UWME_SC_PHASE_CALLBACKS_TRACING}")
