// Entry point shared by every test executable: SystemC owns main(), so GoogleTest runs from
// sc_main. SystemC warnings and errors are turned into exceptions so that a test fails on them.
#include <cstdlib>

#include <gtest/gtest.h>
#include <systemc>

// The library prints its banner before sc_main runs; a static initializer runs earlier still.
static const bool kNoBanner = setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1) == 0;

int sc_main(int argc, char* argv[]) {
  (void)kNoBanner;
  sc_core::sc_report_handler::set_actions(sc_core::SC_WARNING, sc_core::SC_THROW);
  sc_core::sc_report_handler::set_actions(sc_core::SC_ERROR, sc_core::SC_THROW);
  // The deprecation notice about IEEE 1666 is informational and not an error in a test.
  sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated", sc_core::SC_DO_NOTHING);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
