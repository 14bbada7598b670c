# Frame grabber (thesis 6.2.6): PAL capture, dual-clock FIFO, two alternating frame
# memories written in bursts (frame_grabber.h).
add_library(uwme_rtl_frame_grabber STATIC frame_grabber.cpp)
target_link_libraries(uwme_rtl_frame_grabber PUBLIC uwme_systemc_common uwme_rtl_clock uwme_rtl_video_line)

# Loosely-timed TLM-2.0 view (frame_grabber_lt.h): the video-line target, frame memory
# k mod 2, the reservation of each memory until the board releases it.
add_library(uwme_tlm_frame_grabber STATIC frame_grabber_lt.cpp)
target_link_libraries(uwme_tlm_frame_grabber PUBLIC uwme_rtl_frame_grabber uwme_board_protocol)
