// The image out of the Cell model (PPE Algorithm 2 + SPE Algorithm 3, mesh data only through
// modelled DMA) equals the golden VF-Ray float path bit for bit: small meshes and images, a
// non-convex mesh (Oxygen Post: rays enter several times), the PPE-only baseline, and Blunt
// Fin at a small size. Fault injection shows the check is not circular.
#include <gtest/gtest.h>

#include <string>

#include "models/cell/testbench/bench.h"
#include "models/cell/tests/views.h"
#include "reference/error.h"

using namespace vrw;
using namespace vrw::bench::cell;
using vrw::bench::GoldenCheck;

using vrw::cell_tests::kTetra;
using vrw::cell_tests::view;

namespace {

CellOptions spes(int n) {
  CellOptions o;
  o.machine.spes = n;
  return o;
}

}  // namespace

TEST(CellImage, TetraMeshIsBitExact) {
  const vfray::TetMesh m = load_mesh(kTetra + "tetraMesh.vtk");
  const RenderParams p = view(40);
  const CellResult r = run_cell(m, p, spes(2));
  const GoldenCheck c = check_against_golden(m, p, r.image);
  EXPECT_TRUE(c.exact()) << c.summary();
  EXPECT_GT(r.counters.rays, 100u);
  EXPECT_EQ(r.hazards.size(), 0u);
  // Each SPE walked rays, fetched its cells by DMA, and kept within its local store.
  for (const auto& s : r.spes) {
    EXPECT_GT(s.rays, 0u);
    EXPECT_GT(s.dma_gets, s.rays);
    EXPECT_LE(s.ls_high_water, 256u * 1024u);
    EXPECT_GT(s.ls_high_water, 128u * 1024u);
  }
}

TEST(CellImage, CylinderIsBitExactWithSixSpes) {
  const vfray::TetMesh m = load_mesh(kTetra + "CylinderLinear.vtk");
  const RenderParams p = view(48, 60, -30);
  const CellResult r = run_cell(m, p, spes(6));
  const GoldenCheck c = check_against_golden(m, p, r.image);
  EXPECT_TRUE(c.exact()) << c.summary();
  EXPECT_GT(r.counters.cells, 1000u);
}

TEST(CellImage, NonConvexOxygenPostIsBitExact) {
  const vfray::TetMesh m = load_mesh(kTetra + "post.vtk");
  const RenderParams p = view(48, 10, 80);
  const CellResult r = run_cell(m, p, spes(6));
  const GoldenCheck c = check_against_golden(m, p, r.image);
  EXPECT_TRUE(c.exact()) << c.summary();
  EXPECT_GT(r.counters.multi_segment_pixels, 0u);  // rays that enter the mesh more than once
}

TEST(CellImage, PpeOnlyBaselineIsBitExact) {
  const vfray::TetMesh m = load_mesh(kTetra + "CylinderLinear.vtk");
  const RenderParams p = view(32);
  CellOptions o;
  o.ppe_only = true;
  const CellResult r = run_cell(m, p, o);
  const GoldenCheck c = check_against_golden(m, p, r.image);
  EXPECT_TRUE(c.exact()) << c.summary();
  EXPECT_GT(r.ppe.l1_misses, 0u);
}

TEST(CellImage, BluntFinIsBitExact) {
  const vfray::TetMesh m = load_mesh(kTetra + "bluntfin_q0density.off");
  const RenderParams p = view(48);
  const CellResult r = run_cell(m, p, spes(6));
  const GoldenCheck c = check_against_golden(m, p, r.image);
  EXPECT_TRUE(c.exact()) << c.summary();
}

TEST(CellImage, FaultWrongDmaAddressIsCaught) {
  const vfray::TetMesh m = load_mesh(kTetra + "CylinderLinear.vtk");
  const RenderParams p = view(32);
  CellOptions o = spes(2);
  o.faults.wrong_address = true;
  const CellResult r = run_cell(m, p, o);
  const GoldenCheck c = check_against_golden(m, p, r.image);
  EXPECT_FALSE(c.exact()) << "fetching the wrong cell by DMA did not change the image";
}

TEST(CellImage, FaultMissingTagWaitIsAHazard) {
  const vfray::TetMesh m = load_mesh(kTetra + "CylinderLinear.vtk");
  const RenderParams p = view(32);
  CellOptions o = spes(2);
  o.faults.skip_tag_wait = true;
  try {
    run_cell(m, p, o);
    FAIL() << "a missing tag wait was not reported";
  } catch (const std::exception& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("hazard: load from local-store"), std::string::npos) << w;
    EXPECT_NE(w.find("cell.SPE"), std::string::npos) << w;
    EXPECT_NE(w.find("DMA tag"), std::string::npos) << w;
  }
}

TEST(CellImage, FaultMissingTagWaitReadsStaleDataAndTheImageDiffers) {
  const vfray::TetMesh m = load_mesh(kTetra + "CylinderLinear.vtk");
  const RenderParams p = view(32);
  CellOptions o = spes(2);
  o.faults.skip_tag_wait = true;
  o.hazards_fatal = false;
  const CellResult r = run_cell(m, p, o);
  EXPECT_GT(r.hazards.size(), 0u);
  EXPECT_FALSE(check_against_golden(m, p, r.image).exact());
}

TEST(CellImage, InvalidParametersAreOneLine) {
  const vfray::TetMesh m = load_mesh(kTetra + "tetraMesh.vtk");
  CellOptions o = spes(9);
  try {
    run_cell(m, view(16), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cell: SPEs 9 must be between 1 and 8");
    EXPECT_EQ(e.code(), kExitUsage);
  }
  o = spes(2);
  o.machine.mic.memory_bytes = 1 << 20;  // 1 MB cannot hold Blunt Fin
  const vfray::TetMesh bf = load_mesh(kTetra + "bluntfin_q0density.off");
  try {
    run_cell(bf, view(16), o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit in the 1 MB main memory"), std::string::npos) << e.what();
    EXPECT_EQ(e.code(), kExitUsage);
  }
}
