# PCI bus-master DMA between host memory and the accelerator (pci_dma.h).
add_library(uwme_rtl_pci STATIC pci_dma.cpp)
target_link_libraries(uwme_rtl_pci PUBLIC uwme_systemc_common uwme_rtl_clock)

# Loosely-timed TLM-2.0 view (pci_dma_lt.h): one DMA block per b_transport.
add_library(uwme_tlm_pci STATIC pci_dma_lt.cpp)
target_link_libraries(uwme_tlm_pci PUBLIC uwme_rtl_pci uwme_reference)
