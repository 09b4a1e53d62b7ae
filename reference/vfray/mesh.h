// Tetrahedral meshes for VF-Ray (Section V of the Cell BE paper): the three
// lists built once per mesh, before any view.
//
//   L_v   vertices: x, y, z and the scalar, four floats (the Cell code's
//         128-bit `Point`). The scalar is stored normalised to the transfer
//         function's domain [0,1] through the value window [lo, hi].
//   L_c   cells: four vertex indices and four neighbour indices, the neighbour
//         n[j] sharing the face opposite vertex v[j], -1 on the boundary (the
//         Cell code's two 128-bit vectors per cell).
//   L_ext external faces: the cell and the local face, plus whether the
//         face's canonical vertex order must be reversed to point outwards.
//
// Zero-volume and negatively oriented cells are legal. Nothing in the walk
// depends on a cell's orientation; only boundary faces need an outward
// direction, and that is made consistent over the boundary surface (see
// orient_boundary in mesh.cpp), so a sliver on the boundary cannot flip one.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace vrw::vfray {

struct Vertex {
  float x, y, z, s;  // s: normalised scalar in [0,1]
};
// 32-byte aligned, so every cell sits in one cache line (at the 16-byte alignment of a plain
// allocation, every other cell straddled two, and a walk's step touched both).
struct alignas(32) Cell {
  std::array<int32_t, 4> v;  // vertex indices
  std::array<int32_t, 4> n;  // n[j]: neighbour across the face opposite v[j]; -1 = boundary
};
static_assert(sizeof(Vertex) == 16 && sizeof(Cell) == 32, "L_v and L_c keep the Cell BE's 128-bit layout");

// An external face: cell * 4 + local face, and bit 31 set when the canonical
// order kFaceVerts[j] points into the mesh rather than out of it.
struct ExtFace {
  uint32_t code;
  uint32_t cell() const { return (code & 0x7fffffffu) >> 2; }
  int face() const { return int(code & 3u); }
  bool flipped() const { return (code >> 31) != 0; }
};

// Local vertex order of the face opposite vertex j. For a positively oriented
// cell (det[v1-v0, v2-v0, v3-v0] > 0) each order is counter-clockwise seen
// from outside, i.e. its right-hand normal points out of the cell.
inline constexpr int kFaceVerts[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// Largest cell count the 31-bit face codes can address.
inline constexpr size_t kMaxCells = (size_t(1) << 29) - 1;

struct TetMesh {
  std::vector<Vertex> lv;     // L_v
  std::vector<Cell> lc;       // L_c
  std::vector<ExtFace> lext;  // L_ext
  // L_c's links, one word per face, filled by build_connectivity(). For face f of cell c with
  // neighbour n = lc[c].n[f] (0 on the boundary): bits 2s..2s+1 hold the slot in lc[n] of
  // vertex lc[c].v[s] for each s != f, bits 2f..2f+1 the slot of lc[n]'s vertex off the shared
  // face (its face index for that face), and bits 32-63 that vertex (its L_v index). A walk
  // stepping into n reads the slots of the face's vertices here instead of searching n's four
  // vertices, and knows n's opposite vertex, whose projection it prefetches, before it reads n.
  // 32 bytes a cell beside L_c's 32: 6 % faster walks on Blunt Fin and Oxygen Post.
  std::vector<uint64_t> lc_links;
  std::string name;                     // file name or generator spec, for messages
  std::string scalar_name;              // which scalar the mesh carries
  double window_lo = 0, window_hi = 1;  // native scalar values mapped to 0 and 1
  std::array<double, 3> bbox_min{0, 0, 0}, bbox_max{0, 0, 0};
  // Opacity in the transfer function is per this world length (the regular
  // casters use one voxel). Readers set the mean cell edge length; the
  // volume tetrahedraliser sets the volume's smallest spacing, so the same TF
  // means the same thing on both.
  double unit_length = 1;
  // Filled by build_connectivity().
  size_t zero_volume_cells = 0, negative_cells = 0, interior_faces = 0;
  double preprocess_seconds = 0;

  size_t bytes_lv() const { return lv.capacity() * sizeof(Vertex); }
  size_t bytes_lc() const { return lc.capacity() * sizeof(Cell); }
  size_t bytes_lc_links() const { return lc_links.capacity() * sizeof(uint64_t); }
  size_t bytes_lext() const { return lext.capacity() * sizeof(ExtFace); }
  double native(float s) const { return window_lo + s * (window_hi - window_lo); }
  // Native data value -> normalised TF domain [0,1] (clamped), like Volume::normalize.
  double normalize(double v) const;
  nlohmann::json to_json() const;
};

struct MeshOptions {
  bool window_given = false;
  double window_lo = 0, window_hi = 1;  // native window (default: the scalar's min:max)
  double unit_length = 0;               // 0: mean cell edge length
  bool scalars_normalised = false;      // lv[].s is already in [0,1] (window_given must be set)
};

// Readers fill lv (with the native scalar in s) and lc[i].v directly, so a
// large mesh never exists twice in memory; finish_mesh() then validates
// (finite values, indices in range, no vertex repeated in a cell, no face
// shared by more than two cells), normalises the scalars, computes the bounding
// box and unit length, and builds the neighbours and L_ext. Throws
// input_error naming m.name and the problem.
void finish_mesh(TetMesh& m, const MeshOptions& opt = {});

// Build L_c neighbours and L_ext from the vertex indices in lc (neighbours are
// overwritten), then orient the boundary. O(n log n): faces are bucketed by
// their smallest vertex (counting sort) and each bucket sorted. Throws
// input_error when a face is shared by more than two cells.
void build_connectivity(TetMesh& m);

// Six times the signed volume of cell c, in double.
double signed_volume6(const TetMesh& m, const Cell& c);

}  // namespace vrw::vfray
