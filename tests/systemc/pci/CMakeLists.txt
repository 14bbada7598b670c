# PCI DMA (systemc_modules/pci/pci_dma.h). One simulating test per executable.
uwme_add_systemc_test(test_pci_dma SOURCES test_pci_dma.cpp LIBS uwme_rtl_pci TIMEOUT 60)
uwme_add_systemc_test(test_pci_dma_sleep SOURCES test_pci_dma_sleep.cpp LIBS uwme_rtl_pci TIMEOUT 120)
