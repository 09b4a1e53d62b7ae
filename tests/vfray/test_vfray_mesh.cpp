// VF-Ray meshes: readers, the volume tetrahedraliser, L_v/L_c/L_ext
// preprocessing, and clear errors for broken meshes.
#include <cstring>
#include <set>

#include "reference/error.h"
#include "tests/vfray/vfray_test_util.h"

using namespace vfray_test;

namespace {

// Every interior face is seen from both sides: n[j] of c's neighbour points
// back at c across a face with the same three vertices; boundary faces are
// exactly the -1 slots and each appears once in L_ext.
void expect_consistent(const TetMesh& m) {
  size_t boundary = 0;
  for (size_t c = 0; c < m.lc.size(); ++c)
    for (int j = 0; j < 4; ++j) {
      const int32_t nb = m.lc[c].n[size_t(j)];
      if (nb < 0) {
        ++boundary;
        continue;
      }
      std::set<int32_t> f;
      for (int i = 0; i < 4; ++i)
        if (i != j) f.insert(m.lc[c].v[size_t(i)]);
      int back = 0;
      for (int k = 0; k < 4; ++k)
        if (m.lc[size_t(nb)].n[size_t(k)] == int32_t(c)) {
          std::set<int32_t> g;
          for (int i = 0; i < 4; ++i)
            if (i != k) g.insert(m.lc[size_t(nb)].v[size_t(i)]);
          back += g == f;
        }
      ASSERT_EQ(back, 1) << "cell " << c << " face " << j;
      // The neighbour slots: each face vertex's slot in the neighbour, and its off-face slot.
      ASSERT_EQ(m.lc_links.size(), 4 * m.lc.size());
      const uint32_t code = uint32_t(m.lc_links[4 * c + size_t(j)] & 255);
      for (int s = 0; s < 4; ++s) {
        const int q = int(code >> (2 * s) & 3);
        if (s != j)
          EXPECT_EQ(m.lc[size_t(nb)].v[size_t(q)], m.lc[c].v[size_t(s)]) << "cell " << c << " face " << j;
        else {
          EXPECT_EQ(m.lc[size_t(nb)].n[size_t(q)], int32_t(c)) << "cell " << c << " face " << j;
          EXPECT_EQ(m.lc_links[4 * c + size_t(j)] >> 32, uint64_t(m.lc[size_t(nb)].v[size_t(q)]));
        }
      }
    }
  EXPECT_EQ(boundary, m.lext.size());
  std::set<uint32_t> seen;
  for (const ExtFace& e : m.lext) {
    EXPECT_EQ(m.lc[e.cell()].n[size_t(e.face())], -1);
    EXPECT_TRUE(seen.insert(e.code & 0x7fffffffu).second);
  }
}

// Outward-oriented boundary faces enclose the mesh volume (divergence theorem):
// sum over faces of det(a, b, c) = 6 * volume.
double enclosed_volume6(const TetMesh& m) {
  double s = 0;
  for (const ExtFace& e : m.lext) {
    const Cell& c = m.lc[e.cell()];
    const int* f = kFaceVerts[e.face()];
    int32_t a = c.v[size_t(f[0])], b = c.v[size_t(f[1])], d = c.v[size_t(f[2])];
    if (e.flipped()) std::swap(b, d);
    const Vertex &A = m.lv[size_t(a)], &B = m.lv[size_t(b)], &D = m.lv[size_t(d)];
    s += double(A.x) * (double(B.y) * D.z - double(B.z) * D.y) - double(A.y) * (double(B.x) * D.z - double(B.z) * D.x) +
         double(A.z) * (double(B.x) * D.y - double(B.y) * D.x);
  }
  return s;
}

double total_volume6(const TetMesh& m) {
  double s = 0;
  for (const Cell& c : m.lc) s += std::fabs(signed_volume6(m, c));
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const vrw::Error& e) {
    EXPECT_EQ(e.code(), vrw::kExitInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

}  // namespace

TEST(VfrayMesh, TwoCellsShareOneFace) {
  const std::string f = tmp("two.off");
  write_file(f, "5 2\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\n1 1 1 4\n0 1 2 3\n1 2 3 4\n");
  const TetMesh m = read_off(f);
  ASSERT_EQ(m.lv.size(), 5u);
  ASSERT_EQ(m.lc.size(), 2u);
  EXPECT_EQ(m.lext.size(), 6u);
  EXPECT_EQ(m.interior_faces, 1u);
  EXPECT_EQ(m.lc[0].n[0], 1);  // face (1,2,3) is opposite vertex 0 in cell 0
  EXPECT_EQ(m.lc[1].n[3], 0);  // and opposite vertex 4 in cell 1
  EXPECT_DOUBLE_EQ(m.window_lo, 0);
  EXPECT_DOUBLE_EQ(m.window_hi, 4);
  EXPECT_FLOAT_EQ(m.lv[2].s, 0.5f);
  expect_consistent(m);
  EXPECT_NEAR(enclosed_volume6(m), total_volume6(m), 1e-9);
}

TEST(VfrayMesh, SplitVolumeIsConformingAndFillsTheBox) {
  for (int per : {5, 6}) {
    Volume v = make_volume({4, 3, 5}, {1.0, 0.5, 2.0}, "box");
    const TetMesh m = tetrahedralize(v, per);
    EXPECT_EQ(m.lc.size(), size_t(per) * 3 * 2 * 4);
    // Each boundary square splits into two triangles.
    EXPECT_EQ(m.lext.size(), size_t(2 * 2 * (3 * 2 + 3 * 4 + 2 * 4)));
    EXPECT_EQ(m.negative_cells, 0u);
    EXPECT_EQ(m.zero_volume_cells, 0u);
    EXPECT_DOUBLE_EQ(m.unit_length, 0.5);
    expect_consistent(m);
    const double box6 = 6 * 3.0 * 1.0 * 8.0;
    EXPECT_NEAR(total_volume6(m), box6, 1e-9);
    EXPECT_NEAR(enclosed_volume6(m), box6, 1e-9);
  }
}

TEST(VfrayMesh, BluntFinPreprocessing) {
  const TetMesh m = read_off(data("bluntfin_q0density.off"));
  EXPECT_EQ(m.lv.size(), 40960u);
  EXPECT_EQ(m.lc.size(), 187395u);
  EXPECT_EQ(m.zero_volume_cells, 77u);  // where the grid collapses (data README)
  EXPECT_EQ(m.negative_cells, 0u);
  expect_consistent(m);
  // L_ext orientation is outward: the boundary encloses the mesh's volume.
  EXPECT_NEAR(enclosed_volume6(m) / total_volume6(m), 1.0, 1e-6);
  EXPECT_EQ(m.bytes_lv(), 16u * 40960);
  EXPECT_EQ(m.bytes_lc(), 32u * 187395);
  EXPECT_EQ(m.bytes_lc_links(), 32u * 187395);
  EXPECT_EQ(m.bytes_lext(), 4u * m.lext.size());
}

TEST(VfrayMesh, VtkReadersAndScalarChoice) {
  const TetMesh post = read_vtk(data("post.vtk"));  // big-endian binary, FIELD point data
  EXPECT_EQ(post.lv.size(), 2288u);
  EXPECT_EQ(post.lc.size(), 8750u);
  EXPECT_EQ(post.scalar_name, "Pressure");
  expect_consistent(post);

  // Binary with doubles; default = the first one-component array (vel_norm),
  // and the velocity's magnitude agrees with it.
  const TetMesh cyl = read_vtk(data("CylinderLinear.vtk"));
  EXPECT_EQ(cyl.scalar_name, "vel_norm");
  ReadOptions ro;
  ro.scalar = "velocity";
  const TetMesh cylv = read_vtk(data("CylinderLinear.vtk"), ro);
  EXPECT_EQ(cylv.scalar_name, "velocity (magnitude)");
  EXPECT_NEAR(cylv.window_hi, cyl.window_hi, 1e-5 * cyl.window_hi);
  double worst = 0;
  for (size_t i = 0; i < cyl.lv.size(); ++i) worst = std::max(worst, std::fabs(double(cyl.lv[i].s) - cylv.lv[i].s));
  EXPECT_LT(worst, 1e-4);

  const TetMesh tm = read_vtk(data("tetraMesh.vtk"));  // ASCII, empty CELL_DATA section
  EXPECT_EQ(tm.lv.size(), 55u);
  EXPECT_EQ(tm.lc.size(), 160u);
  EXPECT_EQ(tm.negative_cells, 80u);  // half negatively oriented (data README)
  expect_consistent(tm);
  EXPECT_NEAR(enclosed_volume6(tm) / total_volume6(tm), 1.0, 1e-6);
}

TEST(VfrayMesh, AsciiAndBinaryVtkAgree) {
  // The same two cells written both ways.
  const double pts[5][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  const int cells[2][4] = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  std::string a = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n";
  for (auto& p : pts) a += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  a += "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n10\nPOINT_DATA 5\nSCALARS temp float 1\nLOOKUP_TABLE "
       "default\n0 1 2 3 4\n";
  std::string b = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n";
  auto be32 = [&](uint32_t u) {
    for (int s = 24; s >= 0; s -= 8) b += char((u >> s) & 0xff);
  };
  auto bef = [&](float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    be32(u);
  };
  for (auto& p : pts)
    for (double c : p) bef(float(c));
  b += "\nCELLS 2 10\n";
  for (auto& c : cells) {
    be32(4);
    for (int v : c) be32(uint32_t(v));
  }
  b += "\nCELL_TYPES 2\n";
  be32(10);
  be32(10);
  b += "\nPOINT_DATA 5\nFIELD FieldData 1\ntemp 1 5 float\n";
  for (int i = 0; i < 5; ++i) bef(float(i));
  b += "\n";
  write_file(tmp("a.vtk"), a);
  write_file(tmp("b.vtk"), b);
  const TetMesh ma = read_vtk(tmp("a.vtk")), mb = read_vtk(tmp("b.vtk"));
  ASSERT_EQ(ma.lv.size(), mb.lv.size());
  ASSERT_EQ(ma.lc.size(), mb.lc.size());
  EXPECT_EQ(std::memcmp(ma.lv.data(), mb.lv.data(), ma.lv.size() * sizeof(Vertex)), 0);
  EXPECT_EQ(std::memcmp(ma.lc.data(), mb.lc.data(), ma.lc.size() * sizeof(Cell)), 0);
  EXPECT_EQ(ma.scalar_name, "temp");
}

TEST(VfrayMesh, BadMeshesGiveOneClearError) {
  const std::string head = "5 2\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\n1 1 1 4\n";
  struct Case {
    const char* name;
    std::string text;
    const char* expect;
  };
  const Case cases[] = {
      {"range", head + "0 1 2 3\n1 2 3 5\n", "out of range"},
      {"negative", head + "0 1 2 3\n1 2 -3 4\n", "out of range"},
      {"repeat", head + "0 1 2 3\n1 2 2 4\n", "repeats vertex 2"},
      {"nan", "5 2\n0 0 0 0\n1 nan 0 1\n0 1 0 2\n0 0 1 3\n1 1 1 4\n0 1 2 3\n1 2 3 4\n", "non-finite coordinate"},
      {"inf", "5 2\n0 0 0 0\n1 0 0 inf\n0 1 0 2\n0 0 1 3\n1 1 1 4\n0 1 2 3\n1 2 3 4\n", "non-finite scalar"},
      {"truncated", head + "0 1 2 3\n1 2", "truncated"},
      {"garbage", head + "0 1 2 3\n1 2 3 4\nextra\n", "after the last"},
      {"word", head + "0 1 2 3\n1 two 3 4\n", "expected a cell vertex index"},
      {"huge", "100000000 100000000\n0 0 0 0\n", "more than the file"},
      {"empty", "", "truncated"},
      // Three cells on face (1,2,3).
      {"shared", "6 3\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\n1 1 1 4\n-1 -1 -1 5\n0 1 2 3\n1 2 3 4\n1 2 3 5\n",
       "shared by 3 cells"},
  };
  for (const Case& c : cases) {
    const std::string f = tmp(std::string("bad_") + c.name + ".off");
    write_file(f, c.text);
    const std::string msg = error_of([&] { read_off(f); });
    EXPECT_NE(msg.find(f), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name << ": one line";
  }
  const std::string vhead =
      "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n";
  const Case vtk[] = {
      {"hex", vhead + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n12\nPOINT_DATA 4\nSCALARS s float\n0 1 2 3\n",
       "type 12 (hexahedron)"},
      {"noscalar", vhead + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n", "point scalar is needed"},
      {"short", vhead + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 4\nSCALARS s float\n0 1 2\n", "truncated"},
      {"points", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0\n",
       "truncated"},
      {"grid", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n", "not supported"},
      {"magic", "hello\n", "not a legacy VTK file"},
      {"wedge", vhead + "CELLS 1 7\n6 0 1 2 3 0 1\nCELL_TYPES 1\n13\n", "only linear tetrahedra"},
  };
  for (const Case& c : vtk) {
    const std::string f = tmp(std::string("bad_") + c.name + ".vtk");
    write_file(f, c.text);
    const std::string msg = error_of([&] { read_vtk(f); });
    EXPECT_NE(msg.find(f), std::string::npos) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
  }
  ReadOptions ro;
  ro.scalar = "nosuch";
  const std::string msg = error_of([&] { read_vtk(data("post.vtk"), ro); });
  EXPECT_NE(msg.find("have: Pressure"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { read_mesh(tmp("missing.off")); }).find("cannot open"), std::string::npos);
}
