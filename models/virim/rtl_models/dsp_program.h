// The DSP program: the Heidelberg ray-tracing model (Section 3: two lights at 0 and 45
// degrees, absorbed on their way in - shadows - Phong toward the viewer, front-to-back
// compositing, the reflected light attenuated a second time on its way out), run by one DSP
// on each of its scanline planes, one slice at a time, from nothing but the words its FIFO
// delivered. Written from the golden's bit-accurate specification
// (reference/object_order/heidelberg.h, stages 7-11); it does not call the golden.
//
// The program's tables (classification LUTs, light vectors, per-slice light shift and z
// scale) are what the host loads into DSP memory; the widths are the golden's
// ObjectOrderFixedConfig. Per plane the DSP keeps three slices of densities (the along-ray
// gradient needs k-1 and k+1), two of gradients, and per column A, C, T1 (the oblique light's
// transmittance) in local memory; slice k is shaded when slice k+1 has arrived.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace vrw::rtl::virim {

enum class DspShading : int { kHeidelberg = 0, kPhong = 1, kNone = 2 };

struct DspProgram {
  // Widths (the golden's ObjectOrderFixedConfig names).
  int density_bits = 16, grad_bits = 16, lut_value_bits = 12, alpha_bits = 12, color_bits = 8, ks_bits = 8;
  int normal_bits = 12, accum_bits = 16, light_frac_bits = 12;
  DspShading shading = DspShading::kHeidelberg;
  std::vector<uint16_t> alpha_view, alpha_light, rgb, ks;  // 2^lut_value_bits entries (rgb: x3)
  std::vector<uint32_t> spec_pow;                          // 1024 entries
  int64_t ka = 0, kd = 0, intensity[2] = {0, 0}, ert = 0;
  int64_t L[2][3] = {}, H[2][3] = {};
  std::vector<int64_t> shift, zscale;  // per slice
  void validate(const std::string& who, int slices) const;
};

// One plane's state in DSP-local memory.
struct PlaneState {
  std::vector<uint16_t> rho[3];
  std::vector<int16_t> gx[2], gy[2];
  std::vector<int64_t> A, C, T1, next;
  std::vector<uint8_t> done, hit;
  bool shadowed = false;
  long long shaded = 0, early_terminated = 0;
  void reset(int W, int64_t one);
  // The element of slice k (from -1), column u, as it arrived through the FIFO: densities ring
  // slot (k+1)%3, gradients (k+1)%2 (the layout slice() reads).
  void store(int k, int u, uint16_t r, int16_t x, int16_t y) {
    rho[size_t((k + 1) % 3)][size_t(u)] = r;
    gx[size_t((k + 1) % 2)][size_t(u)] = x;
    gy[size_t((k + 1) % 2)][size_t(u)] = y;
  }
};

class HeidelbergProgram {
 public:
  HeidelbergProgram(const DspProgram& prog, int width, int slices);
  // Shades slice k (0 <= k < K) of a plane whose ring holds slices k-1, k, k+1 at
  // (k+0)%3, (k+1)%3, (k+2)%3 and gradients of slice k at (k+1)%2; then moves light 1.
  // Returns true when the light-1 pass ran (the second pass over the columns).
  bool slice(PlaneState& s, int k) const;
  // The plane's pixels: W x RGBA, accum_bits fraction.
  void pixels(const PlaneState& s, int64_t* out) const;

 private:
  const DspProgram& p_;
  int W_, K_;
};

}  // namespace vrw::rtl::virim
