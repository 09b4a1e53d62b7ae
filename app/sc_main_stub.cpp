// libsystemc defines main(), which calls sc_main(); every program that links SystemC must
// define sc_main. vrw has its own main (app/vrw.cpp), which takes precedence over the
// library's, so this one is never entered. One stub for the whole tool, not one per model.
#include <systemc>  // declares sc_main extern "C", as libsystemc calls it

#include "reference/error.h"

int sc_main(int, char**) { return vrw::kExitInternal; }
