// VF-Ray on the Cell (paper section VI): the data as the Cell code lays it out in main
// memory, the PPE program (Algorithm 2), the SPE program (Algorithm 3) and the PPE-only
// baseline (Table II's divisor), all written on the cost layer (tlm/core.h) so their time is
// what they execute.
//
// Main memory (every region 128-byte aligned, [PAPER] VI):
//   L_v            one 128-bit vector per point: x, y, z, scalar (the golden's Vertex)
//   L_c            two 128-bit vectors per cell: 4 vertex indices, 4 neighbours
//   L_ext          external faces (cell * 4 + face, flip bit)
//   rotated L_v    the PPE's rotation: snapped screen X, Y (int32), depth, scalar: one vector
//   visible faces  one vector per visible face: L_ext code and its outward vertices
//   lighting table 4097 bins of node[4] + slope[4] (the golden's table layout)
//   segments       the SPEs' results, one 32-byte record per ray (depth, face, pixel, RGBA)
//   image          the PPE's composited float RGBA
//
// Mailbox protocol: an SPE writes kRequest to its outbound mailbox when it wants a ray; the
// PPE answers with three words (visible-face index, pixel, segment slot), or three kStop.
// After kStop the SPE waits for its last puts and writes kDone.
#pragma once
#include <cstdint>
#include <vector>

#include "models/cell/tlm/cell.h"
#include "reference/render_params.h"
#include "reference/vfray/mesh.h"

namespace vrw::bench::cell {

inline constexpr uint32_t kRequest = 1, kDone = 2, kStop = 0xffffffffu;
inline constexpr int kTableBins = 4096;  // the golden's lighting-table resolution (vfray.h)
inline constexpr int kSubBits = 12;      // the golden's 1/4096-pixel snap (vfray.h)

struct Faults {
  bool wrong_address = false;  // the SPE fetches each next cell from one cell further on
  bool skip_tag_wait = false;  // the SPE uses the next cell without waiting for its DMA tag
};

// Where the PPE put things (effective addresses) and the frame's constants.
struct Layout {
  uint64_t lv = 0, lc = 0, lext = 0, pv = 0, vis = 0, tables = 0, exit_table = 0, segs = 0, image = 0;
  uint64_t seg_slots = 0;
  int width = 0, height = 0;
  uint32_t nv = 0, nc = 0, next = 0;
  float inv_unit = 1, ert = 0.99f, zero_below = 0;
  double ps = 1, zc0 = 0;
  double eye[3], right[3], down[3], fwd[3], origin[3];
};

struct FrameCounters {
  uint64_t visible_faces = 0, rays = 0, cells = 0, walk_failures = 0, multi_segment_pixels = 0;
};

// Host setup (untimed, as the program's load and the TF's table filling): writes L_v, L_c,
// L_ext, the lighting table and the exit table into the machine's main memory and
// reserves the per-frame regions. Throws param_error when something does not fit.
Layout load_frame(cellbe::CellMachine& m, const vfray::TetMesh& mesh, const RenderParams& p);

// The programs. The PPE program writes the image into Layout::image.
void ppe_cell_program(cellbe::Ppe& ppe, const Layout& L, int spes, FrameCounters* fc);
void ppe_only_program(cellbe::Ppe& ppe, const Layout& L, FrameCounters* fc);
void spe_program(cellbe::Spe& spe, const Layout& L, const Faults& f);

// The local-store budget of the SPE program (name, bytes), for the stats and the overflow test.
std::vector<std::pair<const char*, uint32_t>> spe_ls_budget(const cellbe::CellParams& p);

}  // namespace vrw::bench::cell
