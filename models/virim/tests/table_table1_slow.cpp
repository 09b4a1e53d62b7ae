// Table 1 (Section 3.4) from simulated time, row 3: 8 modules, 256^3 at 10 Hz, within 10 %
// (slow label: eight modules each load the 256^3 volume, about 20 s).
#include "models/virim/tests/table1_check.h"

using namespace vrw::bench::virim;

TEST(VirimTable1, Table1Row3EightModules256Cubed) { check_table1_row(2); }
