// Entry point of SystemC test binaries. libsystemc defines main(), which calls sc_main(); this
// sc_main runs GoogleTest. SystemC errors become exceptions (test failures), and SystemC
// warnings fail the running test too: a model that warns is a model with a problem.
#include <gtest/gtest.h>

#include "testbench/common/sc_support.h"

namespace {
void fail_on_warning(const std::string& message) { ADD_FAILURE() << message; }
}  // namespace

int sc_main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  vrw::sc::install_report_handler();
  vrw::sc::set_warning_hook(fail_on_warning);
  return RUN_ALL_TESTS();
}
