// Mesh readers and the regular-volume tetrahedraliser.
//
//   .off  text: a line "nv nt", nv lines "x y z scalar", nt lines of four
//         0-based vertex indices (the format of ../shared/data/tetra/).
//         Streamed in 1 MiB chunks, so reading never holds the file and the
//         lists at once.
//   .vtk  legacy VTK unstructured grid, ASCII or BINARY (big-endian), file
//         versions 2.0-4.2 (CELLS with a count per cell) and 5.x
//         (OFFSETS/CONNECTIVITY); linear tetrahedra only (cell type 10);
//         the point scalar chosen by name from SCALARS or FIELD arrays of
//         POINT_DATA (a multi-component array gives its magnitude).
//   volume split into tetrahedra, 5 per cube (alternating with the parity of
//         i+j+k so neighbouring cubes agree on their face diagonals) or 6 per
//         cube (all sharing the cube's main diagonal). Vertices are the
//         voxels, at the volume's world positions; the scalar is the voxel's
//         normalised datapath value, exactly what the image-order caster
//         samples, so the two casters see the same data and transfer function.
#pragma once
#include <string>

#include "reference/vfray/mesh.h"
#include "reference/volume.h"

namespace vrw::vfray {

struct ReadOptions {
  MeshOptions mesh;
  std::string scalar;  // VTK array name; empty: the first point scalar in the file
};

TetMesh read_off(const std::string& path, const ReadOptions& opt = {});
TetMesh read_vtk(const std::string& path, const ReadOptions& opt = {});
// Dispatch on the extension: .off, .vtk; anything else is an error.
TetMesh read_mesh(const std::string& path, const ReadOptions& opt = {});
bool is_mesh_file(const std::string& path);

// Regular volume -> conforming tetrahedral mesh (5 or 6 cells per cube), all
// cells positively oriented. unit_length = the smallest voxel spacing.
TetMesh tetrahedralize(const Volume& vol, int per_cube = 5);

}  // namespace vrw::vfray
