# PCI bus-master DMA between host memory and the accelerator (pci_dma.h).
add_library(uwme_rtl_pci STATIC pci_dma.cpp)
target_link_libraries(uwme_rtl_pci PUBLIC uwme_systemc_common uwme_rtl_clock)
