# Corner detector, RTL view (thesis 6.2.1): window generators, Prewitt, products, sums,
# P, non-maximum suppression and the SPE array, one clocked process.
add_library(uwme_rtl_corner_detector STATIC corner_detector.cpp)
target_link_libraries(uwme_rtl_corner_detector PUBLIC uwme_systemc_common uwme_reference uwme_rtl_clock uwme_rtl_video_line)

# Loosely-timed TLM-2.0 view (corner_detector_lt.h): the field's lines in, the reference
# kernel's list out with the RTL's latency.
add_library(uwme_tlm_corner_detector STATIC corner_detector_lt.cpp)
target_link_libraries(uwme_tlm_corner_detector PUBLIC uwme_systemc_common uwme_reference)
