// SystemC as the model uses it, on 2.3.4 and on 3.0 (IEEE 1666-2023). 1666-2023 deprecates
// SC_HAS_PROCESS: SC_THREAD finds the module's type itself. Before 3.0 the type must be named,
// so RAYCROSS_THREAD(Type, method) names it and registers the thread in either version without
// SC_HAS_PROCESS or SC_CTOR; RAYCROSS_METHOD does the same for a method process.
#pragma once

#include <cstdint>

#include <systemc>

#if SC_VERSION_MAJOR >= 3
#define RAYCROSS_THREAD(module_type, method) SC_THREAD(method)
#define RAYCROSS_METHOD(module_type, method) SC_METHOD(method)
#else
#define RAYCROSS_THREAD(module_type, method) \
  declare_thread_process(method##_handle, #method, module_type, method)
#define RAYCROSS_METHOD(module_type, method) \
  declare_method_process(method##_handle, #method, module_type, method)
#endif

namespace raycross {

// The kernel's time in ticks. sc_time_stamp() is a library call, and a block asks for the time
// several times per object; the simulation context's own accessor is inline. The context is
// read directly: sc_get_curr_simcontext() may create one, which keeps compilers from inlining
// it, and a model's blocks only run once it exists.
inline std::uint64_t kernel_ticks() { return sc_core::sc_curr_simcontext->time_stamp().value(); }

}  // namespace raycross
