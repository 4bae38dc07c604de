// Forced into every source of the kernel-free layers (util, datapath, input, reference,
// architecture; see CMakeLists.txt). They may use SystemC's fixed-point datatypes, included
// here first, but not its simulation kernel: the kernel's names are poisoned from here on, so
// including <systemc> or naming a module, event, channel or process fails to compile.
#pragma once

#include <sysc/datatypes/fx/fx.h>

#pragma GCC poison sc_module sc_module_name sc_event sc_signal sc_fifo sc_port sc_export
#pragma GCC poison sc_start sc_stop sc_spawn sc_clock sc_trace_file SC_MODULE SC_THREAD SC_METHOD
