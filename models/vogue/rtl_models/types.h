// What travels on VOGUE's internal ports, stage by stage (Figure 4a of the paper):
//   ASQ -> VoluMem   AccessReq     eight voxel coordinates of one access, and the sample's tag
//   VoluMem -> REX   Octet         the eight voxels of that access
//   REX -> LUTs      RexSample     sample value S, gradient G, |G|
//   LUTs -> COLOSSUS -> COMET      ShadedSample (classification, then the light sums and colour)
//   COMET -> frame buffer          PixelWrite
// and the access pattern of the three gradient modes: which eight voxels of the 4x4x4
// neighbourhood (offsets -1..2 around the cell's base voxel) access a fetches.
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <systemc>

namespace vrw::rtl::vogue {

// Access a (0..6) of a sample, lane n (bits x, y, z of n): the offset of that voxel from the
// cell's base voxel. Access 0 is the cell (Figure 3a); 1-3 the two faces beyond the cell along
// x, y, z (Figures 3b-d: with the cell, the central differences at the eight corners); 4-6
// the twelve edges of the 4x4x4 block whose two other coordinates are both outside the cell
// (Figures 3e-g: with 0-3, the 56 voxels of Eq. 2's stencils at the corners). A lane's bit
// picks, per axis, offset {0, 1} (inside) or {-1, 2} (outside): both pairs differ by an odd
// amount, so the eight lanes of every access fall in the eight parity classes of (x, y, z),
// that is in the eight VoluMem banks, whatever the base.
inline void access_offset(int access, int lane, int d[3]) {
  static constexpr int kOut[7] = {0, 1, 2, 4, 6, 5, 3};  // axes (bit mask) outside the cell, per access
  for (int a = 0; a < 3; ++a) {
    const int bit = (lane >> a) & 1;
    d[a] = (kOut[access] >> a) & 1 ? (bit ? 2 : -1) : bit;
  }
}

// The sample a pipeline item belongs to; set by the ASQ, carried to COMET.
struct SampleTag {
  int32_t ray = -1;          // index in the ray table
  int32_t pixel = -1;        // frame-buffer pixel of the ray
  int32_t k = 0;             // sample index along the ray
  bool last = false;         // the ray's last sample
  int64_t P[3] = {0, 0, 0};  // position, index space, pos_frac_bits
  int32_t w[3] = {0, 0, 0};  // interpolation weights, weight_bits
  int64_t cue = 0;           // depth-cue ramp cue0 + k*dcue, 24-bit fraction
  bool operator==(const SampleTag& o) const {
    return ray == o.ray && pixel == o.pixel && k == o.k && last == o.last && P[0] == o.P[0] && P[1] == o.P[1] &&
           P[2] == o.P[2] && w[0] == o.w[0] && w[1] == o.w[1] && w[2] == o.w[2] && cue == o.cue;
  }
};

struct AccessReq {
  int32_t access = 0;  // 0..6
  int32_t x[8] = {}, y[8] = {}, z[8] = {};
  SampleTag tag;
  bool operator==(const AccessReq& o) const {
    for (int n = 0; n < 8; ++n)
      if (x[n] != o.x[n] || y[n] != o.y[n] || z[n] != o.z[n]) return false;
    return access == o.access && tag == o.tag;
  }
};

struct Octet {
  int32_t access = 0;
  uint16_t v[8] = {};
  SampleTag tag;
  bool operator==(const Octet& o) const {
    for (int n = 0; n < 8; ++n)
      if (v[n] != o.v[n]) return false;
    return access == o.access && tag == o.tag;
  }
};

struct RexSample {
  SampleTag tag;
  int64_t S = 0;             // voxel_bits
  int64_t g[3] = {0, 0, 0};  // after width shift, clamp and axis scale
  int64_t mag = 0;           // floor(sqrt(|g|^2))
  bool operator==(const RexSample& o) const {
    return tag == o.tag && S == o.S && g[0] == o.g[0] && g[1] == o.g[1] && g[2] == o.g[2] && mag == o.mag;
  }
};

struct ShadedSample {
  RexSample r;
  int32_t vi = 0;     // LUT value index
  int32_t alpha = 0;  // alpha_bits
  bool opaque = false;
  int32_t rgb[3] = {0, 0, 0};
  int32_t ks = 0;
  int64_t diff = 0, spec = 0;  // light sums so far (normal_bits), COLOSSUS cascade
  int64_t c[3] = {0, 0, 0};    // shaded colour (accum_bits), set by the last COLOSSUS
  bool operator==(const ShadedSample& o) const {
    return r == o.r && vi == o.vi && alpha == o.alpha && opaque == o.opaque && rgb[0] == o.rgb[0] &&
           rgb[1] == o.rgb[1] && rgb[2] == o.rgb[2] && ks == o.ks && diff == o.diff && spec == o.spec &&
           c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2];
  }
};

struct PixelWrite {
  int32_t pixel = -1;
  int32_t rgba[4] = {0, 0, 0, 0};
  bool operator==(const PixelWrite& o) const {
    return pixel == o.pixel && rgba[0] == o.rgba[0] && rgba[1] == o.rgba[1] && rgba[2] == o.rgba[2] &&
           rgba[3] == o.rgba[3];
  }
};

std::ostream& operator<<(std::ostream& os, const SampleTag& t);
std::ostream& operator<<(std::ostream& os, const AccessReq& r);
std::ostream& operator<<(std::ostream& os, const Octet& o);
std::ostream& operator<<(std::ostream& os, const RexSample& s);
std::ostream& operator<<(std::ostream& os, const ShadedSample& s);
std::ostream& operator<<(std::ostream& os, const PixelWrite& p);

// VCD: the fields a waveform follows (ray, sample index, position; data values).
void sc_trace(sc_core::sc_trace_file* tf, const SampleTag& t, const std::string& name);
void sc_trace(sc_core::sc_trace_file* tf, const AccessReq& r, const std::string& name);
void sc_trace(sc_core::sc_trace_file* tf, const Octet& o, const std::string& name);
void sc_trace(sc_core::sc_trace_file* tf, const RexSample& s, const std::string& name);
void sc_trace(sc_core::sc_trace_file* tf, const ShadedSample& s, const std::string& name);
void sc_trace(sc_core::sc_trace_file* tf, const PixelWrite& p, const std::string& name);

}  // namespace vrw::rtl::vogue
