# Frame grabber (thesis 6.2.6): PAL capture, dual-clock FIFO, two alternating frame
# memories written in bursts (frame_grabber.h).
add_library(uwme_rtl_frame_grabber STATIC frame_grabber.cpp)
target_link_libraries(uwme_rtl_frame_grabber PUBLIC uwme_systemc_common uwme_rtl_clock)
