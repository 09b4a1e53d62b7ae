// The golden's SPE-order float mode (FloatMode::kSpe): the Cell SPU's truncating single
// precision with fused multiply-adds, the mode the Cell model's SPU arithmetic is checked
// against. It is a real mode (its image is not the IEEE image, but close to it), it leaves
// the default float path alone, and it refuses what it does not cover.
#include <cstring>

#include "reference/error.h"
#include "tests/vfray/vfray_test_util.h"

using namespace vfray_test;

namespace {
size_t differing(const Image& a, const Image& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) n += std::memcmp(&a.rgba[i], &b.rgba[i], 4) != 0;
  return n;
}
}  // namespace

TEST(VfraySpeMode, DiffersFromIeeeButIsClose) {
  const TetMesh m = read_mesh(std::string(VRW_DATA_DIR) + "/tetra/CylinderLinear.vtk");
  RenderParams p = params(48, 48, 60, -30, tf_linear(0.6));
  VfrayParams ieee, spe;
  spe.float_mode = FloatMode::kSpe;
  VfrayStats st;
  const Image a = render_vfray(m, p, ieee), b = render_vfray(m, p, spe, &st);
  EXPECT_EQ(st.walk_failures, 0);
  EXPECT_GT(differing(a, b), a.rgba.size() / 20);
  EXPECT_GT(compare_images(a, b).psnr, 90.0);  // an ulp or so per operation
  p.threads = 3;  // the mode is deterministic and thread-count invariant like the IEEE path
  EXPECT_EQ(differing(b, render_vfray(m, p, spe)), 0u);
}

TEST(VfraySpeMode, TheDefaultFloatPathIsUnchangedByTheModeExisting) {
  const TetMesh m = read_mesh(std::string(VRW_DATA_DIR) + "/tetra/tetraMesh.vtk");
  RenderParams p = params(32, 32, 30, 20, tf_linear(0.5));
  VfrayParams def, ieee;
  ieee.float_mode = FloatMode::kIeee;
  EXPECT_EQ(differing(render_vfray(m, p, def), render_vfray(m, p, ieee)), 0u);
}

TEST(VfraySpeMode, RefusesWhatItDoesNotCover) {
  const TetMesh m = read_mesh(std::string(VRW_DATA_DIR) + "/tetra/tetraMesh.vtk");
  RenderParams p = params(16, 16, 30, 20, tf_linear(0.5));
  VfrayParams spe;
  spe.float_mode = FloatMode::kSpe;
  spe.precision = Precision::kDouble;
  EXPECT_THROW(render_vfray(m, p, spe), vrw::Error);
  spe.precision = Precision::kFloat;
  p.view.perspective = true;
  EXPECT_THROW(render_vfray(m, p, spe), vrw::Error);
  p.view.perspective = false;
  p.projection = Projection::kMip;
  EXPECT_THROW(render_vfray(m, p, spe), vrw::Error);
}
