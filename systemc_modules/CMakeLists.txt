# The accelerator's SystemC views (RTL and TLM). Built only with UWME_WITH_SYSTEMC=ON;
# cmake/UwmeSystemC.cmake has defined uwme::systemc by the time this folder is read.

# uwme_systemc_common: what every SystemC module, testbench and test builds with:
# SystemC itself (same C++ standard as the library) and includes relative to the
# project root, e.g. #include "systemc_modules/common/sc_compat.h".
add_library(uwme_systemc_common INTERFACE)
target_include_directories(uwme_systemc_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_systemc_common INTERFACE uwme::systemc)
target_compile_features(uwme_systemc_common INTERFACE cxx_std_17)
add_subdirectory(common)          # tracing helpers (windowed VCD, port tracer, GTKWave save files); the pixel line with posted rows; video_timing.h (header only)

# The block libraries (corner detector, matcher, frame buffers, PCI, ...) are added
# below by their owners, each linking uwme_systemc_common.

# One folder per block of thesis fig. 6.1.
add_subdirectory(clock)            # gated clocks: clock domains stop when every block in them sleeps
add_subdirectory(corner_detector)  # window generators, Prewitt, sums, P, NMS, SPE array
add_subdirectory(matcher)          # PE array (Yang), PPE, max block, window buffers
add_subdirectory(frame_buffer)     # SDRAM channel model and memory controller
add_subdirectory(pci)              # PCI target / DMA model
add_subdirectory(address_generator) # corner addresses -> search centres, window prefetch
add_subdirectory(texture_unit)     # texture rejection of the matched pairs (thesis 4.4 in hardware)
add_subdirectory(frame_grabber)    # PAL capture, dual-clock FIFO, double-buffered SDRAM writes
add_subdirectory(board_protocol)   # the host protocol: host-memory map, prediction codec, drop reasons (no SystemC)
add_subdirectory(board_controller) # frame sequencing, the crossings between the four clock domains
add_subdirectory(accelerator)      # the board top level: blocks, memory switch
