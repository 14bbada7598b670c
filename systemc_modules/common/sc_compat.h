// Small portability layer between SystemC 2.3.x and SystemC 3.0 (IEEE 1666-2023).
#pragma once

#include <systemc>

// SC_HAS_PROCESS(Module) told SystemC 2.3 (IEEE 1666-2011) the module's type so that
// SC_METHOD/SC_THREAD/SC_CTHREAD can name its member functions in a constructor not
// written with SC_CTOR (e.g. one with extra parameters). IEEE 1666-2023 (SystemC 3.0)
// deduces the type itself and deprecates the macro, so it is spelt only where needed.
// Use UWME_SC_HAS_PROCESS(Module); inside the class, in place of SC_HAS_PROCESS.
#if IEEE_1666_SYSTEMC < 202301L
#define UWME_SC_HAS_PROCESS(Module) SC_HAS_PROCESS(Module)
#else
#define UWME_SC_HAS_PROCESS(Module) static_assert(true, "SC_HAS_PROCESS is not needed")
#endif
