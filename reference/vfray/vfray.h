// The golden VF-Ray caster (Visible Faces Raycasting; Section V and
// Algorithm 1 of the Cell BE paper) for tetrahedral meshes.
//
// Per view: rotate L_v into the camera frame (project every vertex once);
// find the visible faces (external faces facing the viewer); project each and
// rasterise the pixels it covers (its visible set); for each of those rays
// walk the cells through L_c with FindNextFace, integrate light between the
// entry and exit of each cell, keep the exit faces' coefficients in a face
// buffer that the neighbouring rays of the same visible set reuse and that is
// cleared per visible face; stop at the boundary or at full opacity. A ray
// that enters a non-convex mesh several times gets one segment per entry;
// segments are composited in depth order.
//
// Choices the paper leaves open (each written again beside its code):
// * Exact topology. Projected vertex positions are snapped to a grid of
//   1/4096 pixel (kSubpixelBits) and every "which side of this edge is the
//   ray" question is an exact 64-bit integer orientation test, ties broken by
//   shifting the ray by (eps, eps^2) pixels (a real, consistent perturbation).
//   The same edge gives the same answer in every cell, so a ray can neither
//   slip between two cells nor see two exits, and because every cell a ray
//   meets then has exactly two faces the ray crosses, the walk from a
//   boundary face is a simple path: it always terminates, whatever the
//   degeneracies (rays through vertices and edges, zero-volume cells,
//   negatively oriented cells). The snap moves vertices by at most 1/8192
//   pixel across the view; depths and scalars are not snapped.
// * The float path ("as the SPEs compute") does depths, scalars and the
//   lighting integral in single precision; the double path does the same in
//   double, from the same float L_v, to measure the single-precision error.
// * Threads over image tiles: visible faces are binned into kTile-pixel tiles;
//   a thread takes a tile, runs Algorithm 1 for each visible face over the
//   part of its visible set inside the tile, then composites each pixel's
//   segments. Each pixel depends only on its own rays, so images are
//   bit-identical for any thread count; the face buffer only saves work (its
//   entries are pure functions of the face), so it never changes a bit.
// * Lighting integral: emission-absorption with the scalar linear along the
//   segment, opacity a(s) per unit_length as in the regular casters
//   (extinction tau = -ln(1-a)/unit_length, emission = colour * tau, the
//   limit of their step-corrected compositing). Optical depth is exact from
//   a cumulative table of the integral of tau over s; colour uses the
//   opacity-weighted mean colour over the segment (cumulative table of the
//   integral of colour * tau), exact for a constant colour and in error by at
//   most kappa * alpha * (colour range on the segment) per cell otherwise;
//   each pixel's sum of that bound (times transmittance) is reported.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "reference/image.h"
#include "reference/render_params.h"
#include "reference/vfray/mesh.h"
#include "reference/volume.h"

namespace vrw::vfray {

inline constexpr int kSubpixelBits = 12;  // projected positions in 1/4096 pixel
inline constexpr int kTile = 32;          // tile edge in pixels
inline constexpr int kTableBins = 4096;   // lighting-integral table resolution over [0,1]

enum class Precision { kFloat, kDouble };
const char* to_string(Precision p);

// The float path's arithmetic. kIeee: IEEE single precision rounded to nearest, each
// operation rounded on its own. kSpe: the SPE order of the Cell BE paper's SPU kernel (section
// VIII: the SPU truncates single precision and its multiply-add does not round the product):
// every single-precision result rounded toward zero, denormal results flushed to zero, and
// each a*b+c / c-a*b of the SPU kernel fused (fma / fnms). Divide and exp: the truncation of
// the exact quotient and of the double exp (the SDK's frest / expf4 sequences are not
// reproduced bit for bit). Composite projection, orthographic view, float precision only;
// the compositing of a pixel's segments stays IEEE (the PPE does it, and it rounds to nearest).
enum class FloatMode { kIeee, kSpe };
const char* to_string(FloatMode m);

struct VfrayParams {
  Precision precision = Precision::kFloat;
  FloatMode float_mode = FloatMode::kIeee;  // kSpe: only with Precision::kFloat
  int face_buffer = 1024;                   // face-buffer entries per thread (a power of two); 0 = no buffer
  // Skip the lighting integral of cells whose scalars both lie in the TF's
  // fully transparent range at the bottom (their contribution is exact zeros,
  // so the image is the same bit for bit); false integrates every cell.
  bool skip_transparent = true;
  void validate() const;
};

struct VfrayStats {
  // rays = pixels with at least one segment; samples = cells integrated (walked, up to
  // where a ray turns opaque); skipped = cells of them whose lighting integral was skipped
  // (transparent); face-buffer hits + misses = lookups: one a segment and one a cell walked
  // (a ray turning opaque may walk up to 7 cells past its last sample).
  RenderStats base;
  long long visible_faces = 0, visible_set_pixels = 0, segments = 0, multi_segment_pixels = 0;
  long long face_buffer_hits = 0, face_buffer_misses = 0;
  long long walk_failures = 0;  // walks that found no exit face (must stay 0)
  long long max_cells_per_segment = 0;
  double lighting_error_bound = 0;  // largest per-pixel bound on the colour error of the integral
  double cpu_seconds = 0;           // process CPU time of the frame (all threads): robust on a loaded machine
  double project_seconds = 0, visible_seconds = 0, walk_seconds = 0;
  // Bytes of every data structure of the frame (the mesh lists included).
  size_t bytes_lv = 0, bytes_lc = 0, bytes_lc_links = 0, bytes_lext = 0, bytes_projected = 0, bytes_visible = 0,
         bytes_face_buffer = 0, bytes_tables = 0, bytes_segments = 0, bytes_image = 0;
  size_t bytes_total() const {
    return bytes_lv + bytes_lc + bytes_lc_links + bytes_lext + bytes_projected + bytes_visible + bytes_face_buffer +
           bytes_tables + bytes_segments + bytes_image;
  }
  nlohmann::json to_json() const;
};

// A volume standing in for the mesh where the shared code wants one: its
// extent is the mesh's bounding box (so Camera gives the project's view
// convention about the mesh centre) and its value window is the mesh's (so
// transfer functions in native units work). It holds no voxels.
Volume frame_volume(const TetMesh& m);

// Renders with RenderParams' view, transfer function, projection (composite,
// mip or weighted-sum), ert_threshold, xray_gain and threads. Shading, depth
// cueing, gradient opacity and the bit-accurate datapath are not part of
// VF-Ray's optical model and are refused with a param_error.
Image render_vfray(const TetMesh& m, const RenderParams& p, const VfrayParams& vp = {}, VfrayStats* stats = nullptr);

// One ray, step by step, for debugging (`vrw vfray --pixel X Y`).
struct TraceStep {
  int cell;
  int exit_face;       // local face index (opposite vertex) the ray leaves by
  int next_cell;       // -1: the ray leaves the mesh
  double t_in, t_out;  // world distance along the ray
  double s_in, s_out;  // normalised scalar
  double alpha;        // opacity of this cell's segment
  double accumulated;  // opacity of the segment so far
};
struct TraceSegment {
  int entry_face;  // index into L_ext
  std::vector<TraceStep> steps;
  bool failed = false;
  float rgba[4] = {0, 0, 0, 0};
};
struct Trace {
  int x = 0, y = 0;
  std::vector<TraceSegment> segments;  // in depth order
  float rgba[4] = {0, 0, 0, 0};        // the composited pixel
  nlohmann::json to_json() const;
};
Trace trace_pixel(const TetMesh& m, const RenderParams& p, const VfrayParams& vp, int x, int y);

// Peak resident set size of this process so far, in bytes (getrusage).
size_t peak_rss_bytes();

}  // namespace vrw::vfray
