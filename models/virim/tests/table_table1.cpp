// Table 1 (Section 3.4) from simulated time, rows 1 and 2 (1 module 256x256x128 at 2.5 Hz,
// 4 modules at 10 Hz), each within 10 %; row 3 is in table_table1_slow.cpp. Each row is its
// own TEST (process), 5-15 s each.
#include "models/virim/tests/table1_check.h"

using namespace vrw::bench::virim;

TEST(VirimTable1, Table1Row1OneModule256x256x128) { check_table1_row(0); }
TEST(VirimTable1, Table1Row2FourModules256x256x128) { check_table1_row(1); }
