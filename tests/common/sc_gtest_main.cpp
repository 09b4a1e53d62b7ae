// Entry point of SystemC test binaries. libsystemc defines main(), which calls
// sc_main(); this sc_main runs GoogleTest. SystemC reports of error severity
// become exceptions, which GoogleTest records as test failures.
#include <gtest/gtest.h>

#include "sc_support.h"

int sc_main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  vrw::sc::install_report_handler();
  return RUN_ALL_TESTS();
}
