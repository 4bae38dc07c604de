// Compiled as a kernel-free source must be, this has to fail: it reaches the simulation kernel.
#include <systemc>

struct Block : sc_core::sc_module {
  explicit Block(sc_core::sc_module_name name) : sc_core::sc_module(name) {}
};
