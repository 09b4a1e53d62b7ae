// The SPU's own single precision (--float-mode spe: every result truncated toward zero, the
// kernel's multiply-adds fused) against the golden's SPE-order float mode, bit for bit, on
// Blunt Fin and Oxygen Post (non-convex) at small sizes; and the mode is real: its image is
// not the IEEE image, so checking it against the default float path fails.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "models/cell/testbench/bench.h"
#include "models/cell/tests/views.h"
#include "reference/vfray/vfray.h"
#include "testbench/common/child_process.h"

using namespace vrw;
using namespace vrw::bench::cell;
using vrw::bench::GoldenCheck;

using vrw::cell_tests::kTetra;
using vrw::cell_tests::view;

namespace {

CellOptions spe_mode(int spes) {
  CellOptions o;
  o.machine.spes = spes;
  o.machine.spu.float_mode = cellbe::FloatMode::kSpe;
  return o;
}

}  // namespace

TEST(CellSpeFloat, BluntFinIsBitExactAgainstTheGoldenSpeMode) {
  const vfray::TetMesh m = load_mesh(kTetra + "bluntfin_q0density.off");
  const RenderParams p = view(40, 30, 20);
  const CellOptions o = spe_mode(6);
  const CellResult r = run_cell(m, p, o);
  ASSERT_EQ(golden_float_mode(o), vfray::FloatMode::kSpe);
  const GoldenCheck spe = check_against_golden(m, p, r.image, vfray::FloatMode::kSpe);
  EXPECT_TRUE(spe.exact()) << spe.summary();
  // The truncating image is not the round-to-nearest one: the IEEE golden does not match it.
  const GoldenCheck ieee = check_against_golden(m, p, r.image, vfray::FloatMode::kIeee);
  EXPECT_FALSE(ieee.exact()) << "the spe float mode rendered the IEEE image";
  EXPECT_GT(r.counters.cells, 10000u);
}

TEST(CellSpeFloat, NonConvexOxygenPostIsBitExactAgainstTheGoldenSpeMode) {
  const vfray::TetMesh m = load_mesh(kTetra + "post.vtk");
  const RenderParams p = view(40, 10, 80);
  const CellResult r = run_cell(m, p, spe_mode(6));
  const GoldenCheck c = check_against_golden(m, p, r.image, vfray::FloatMode::kSpe);
  EXPECT_TRUE(c.exact()) << c.summary();
  EXPECT_GT(r.counters.multi_segment_pixels, 0u);
  EXPECT_FALSE(check_against_golden(m, p, r.image, vfray::FloatMode::kIeee).exact());
}

TEST(CellSpeFloat, TheGoldenSpeModeDiffersFromIeeeButStaysClose) {
  const vfray::TetMesh m = load_mesh(kTetra + "post.vtk");
  const RenderParams p = view(40, 10, 80);
  vfray::VfrayParams ieee, spe;
  spe.float_mode = vfray::FloatMode::kSpe;
  const Image a = vfray::render_vfray(m, p, ieee), b = vfray::render_vfray(m, p, spe);
  size_t differ = 0;
  double worst = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    differ += std::memcmp(&a.rgba[i], &b.rgba[i], 4) != 0;
    worst = std::max(worst, std::fabs(double(a.rgba[i]) - double(b.rgba[i])));
  }
  EXPECT_GT(differ, a.rgba.size() / 20) << "truncation changed almost no value";
  // Truncation loses at most an ulp per operation: the image moves by a few 1e-6 at most
  // (a bound from the walk's length, not a tolerance on the check, which is bit exact).
  EXPECT_LT(worst, 1e-3);
}

TEST(CellSpeFloat, FusedMultiplyAddsIssueFewerInstructions) {
  const vfray::TetMesh m = load_mesh(kTetra + "tetraMesh.vtk");
  const RenderParams p = view(32, 30, 20);
  CellOptions ieee;
  ieee.machine.spes = 1;
  // One elaboration per process: each frame in a child.
  auto frame = [&](const CellOptions& o) {
    return vrw::bench::run_in_child("cell", [&]() -> nlohmann::json {
      const CellResult r = run_cell(m, p, o);
      return {{"cells", r.counters.cells},
              {"instructions", r.spes[0].core.instructions},
              {"exact", check_against_golden(m, p, r.image, golden_float_mode(o)).exact()}};
    });
  };
  const nlohmann::json a = frame(ieee), b = frame(spe_mode(1));
  ASSERT_EQ(a["cells"], b["cells"]);  // the same walk
  EXPECT_LT(b["instructions"].get<uint64_t>(), a["instructions"].get<uint64_t>());
  EXPECT_TRUE(a["exact"].get<bool>());
  EXPECT_TRUE(b["exact"].get<bool>());
}

TEST(CellSpeFloat, ThePpeOnlyBaselineIsCheckedInIeee) {
  CellOptions o = spe_mode(1);
  o.ppe_only = true;  // the PPE rounds to nearest whatever the SPU does
  EXPECT_EQ(golden_float_mode(o), vfray::FloatMode::kIeee);
}
