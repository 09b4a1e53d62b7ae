#include "models/vogue/rtl_models/rex.h"

#include <algorithm>
#include <cmath>

#include "models/vogue/rtl_models/timing.h"
#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

void RexParams::validate(const std::string& who) const {
  check_range(who, "voxel_bits", voxel_bits, 4, 16);
  check_range(who, "weight_bits", weight_bits, 1, 24);
  check_range(who, "grad_bits", grad_bits, 6, voxel_bits + 2);
  check_range(who, "window FIFO depth", windows, 1, 64);
  check_range(who, "stencil corners per clock", stencil_corners_per_clock, 1, 8);
}

uint64_t bit_serial_sqrt(uint64_t x) {
  uint64_t res = 0, bit = uint64_t(1) << 62;
  while (bit > x) bit >>= 2;
  while (bit) {
    if (x >= res + bit) {
      x -= res + bit;
      res = (res >> 1) + bit;
    } else {
      res >>= 1;
    }
    bit >>= 2;
  }
  return res;
}

uint64_t floor_sqrt(uint64_t x) {
  if (x == 0) return 0;  // empty space: most samples of a frame
  // The square root of the nearest double is within one of the result; the loops correct it.
  // Below 2^62 through signed conversions (one instruction each way on x86-64).
  uint64_t r =
      x < (uint64_t(1) << 62) ? uint64_t(int64_t(std::sqrt(double(int64_t(x))))) : uint64_t(std::sqrt(double(x)));
  if (r > 0xffffffffu) r = 0xffffffffu;
  while (r * r > x) --r;
  while (r < 0xffffffffu && (r + 1) * (r + 1) <= x) ++r;
  return r;
}

REX::REX(sc_core::sc_module_name name, const RexParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  on_clock(&REX::tick);
}

void REX::configure(const RexFrame& f) {
  f_ = f;
  accesses_ = gradient_accesses(f.gradient);
}

int REX::occupancy() const { return rex_occupancy(accesses_, p_.stencil_corners_per_clock); }

namespace {
// kW > 0: the weight width as a constant (the default 8 bits), so the lerps' shifts are
// immediate; 0: the configured width.
template <int kW>
void reconstruct(const RexParams& p_, const RexFrame& f_, const int32_t win[64], const SampleTag& tag, RexSample& r,
                 bool value_only) {
  const int W = kW > 0 ? kW : p_.weight_bits;
  const int64_t half = int64_t(1) << (W - 1);
  auto V = [&](int dx, int dy, int dz) -> int64_t { return win[window_index(dx, dy, dz)]; };
  auto lerp = [&](int64_t a, int64_t b, int64_t w) { return a + (((b - a) * w + half) >> W); };
  const int64_t w[3] = {tag.w[0], tag.w[1], tag.w[2]};
  auto trilerp = [&](const int64_t c[8]) {
    const int64_t a = lerp(c[0], c[1], w[0]), b = lerp(c[2], c[3], w[0]), cc = lerp(c[4], c[5], w[0]),
                  d = lerp(c[6], c[7], w[0]);
    return lerp(lerp(a, b, w[1]), lerp(cc, d, w[1]), w[2]);
  };
  int64_t v[8];
  for (int n = 0; n < 8; ++n) v[n] = V(n & 1, (n >> 1) & 1, n >> 2);
  r.tag = tag;
  r.S = trilerp(v);
  if (value_only) return;  // G and |G| stay 0
  int64_t g[3];
  if (f_.gradient == GradientMode::kFast) {
    auto bilerp = [&](int64_t a, int64_t b, int64_t c, int64_t d, int64_t wu, int64_t wv) {
      return lerp(lerp(a, b, wu), lerp(c, d, wu), wv);
    };
    g[0] = bilerp(2 * (v[1] - v[0]), 2 * (v[3] - v[2]), 2 * (v[5] - v[4]), 2 * (v[7] - v[6]), w[1], w[2]);
    g[1] = bilerp(2 * (v[2] - v[0]), 2 * (v[3] - v[1]), 2 * (v[6] - v[4]), 2 * (v[7] - v[5]), w[0], w[2]);
    g[2] = bilerp(2 * (v[4] - v[0]), 2 * (v[5] - v[1]), 2 * (v[6] - v[2]), 2 * (v[7] - v[3]), w[0], w[1]);
  } else {
    int64_t c[3][8];
    for (int n = 0; n < 8; ++n) {
      const int i = n & 1, j = (n >> 1) & 1, k = n >> 2;
      if (f_.gradient == GradientMode::kCentral4) {
        c[0][n] = V(i + 1, j, k) - V(i - 1, j, k);
        c[1][n] = V(i, j + 1, k) - V(i, j - 1, k);
        c[2][n] = V(i, j, k + 1) - V(i, j, k - 1);
      } else {
        // Eq. 2 at corner (i,j,k), weights doubled: 2 at the axis neighbour, 1 at its four
        // cross neighbours in the plane a = +-1.
        for (int axis = 0; axis < 3; ++axis) {
          auto at = [&](int a, int u, int t) {
            return axis == 0 ? V(i + a, j + u, k + t) : axis == 1 ? V(i + u, j + a, k + t) : V(i + u, j + t, k + a);
          };
          auto side = [&](int a) { return 2 * at(a, 0, 0) + at(a, -1, 0) + at(a, 1, 0) + at(a, 0, -1) + at(a, 0, 1); };
          c[axis][n] = side(1) - side(-1);
        }
      }
    }
    for (int a = 0; a < 3; ++a) {
      g[a] = trilerp(c[a]);
      if (f_.gradient == GradientMode::kStencil7) g[a] = (g[a] * 10923 + 32768) >> 16;
    }
  }
  const int gshift = p_.voxel_bits + 2 - p_.grad_bits;
  const int64_t gmin = -(int64_t(1) << (p_.grad_bits - 1)), gmax = (int64_t(1) << (p_.grad_bits - 1)) - 1;
  for (int a = 0; a < 3; ++a) {
    g[a] = std::min(gmax, std::max(gmin, g[a] >> gshift));
    r.g[a] = (g[a] * f_.axis_scale[size_t(a)] + 8192) >> 14;
  }
  r.mag = int64_t(floor_sqrt(uint64_t(r.g[0] * r.g[0] + r.g[1] * r.g[1] + r.g[2] * r.g[2])));
}
}  // namespace

void rex_reconstruct(const RexParams& p, const RexFrame& f, const int32_t win[64], const SampleTag& tag, RexSample& r,
                     bool value_only) {
  if (p.weight_bits == 8)
    reconstruct<8>(p, f, win, tag, r, value_only);
  else
    reconstruct<0>(p, f, win, tag, r, value_only);
}

void REX::tick() {
  if (rst.read()) {
    fifo_.clear();
    outq_.clear();
    out_valid.write(false);
    win_free.write(false);
    return;
  }
  ++edge_;
  // Output register: the result due at this edge.
  bool ov = false;
  if (!outq_.empty() && outq_.front().first == edge_) {
    out_reg_ = outq_.front().second;
    outq_.pop_front();
    out.write(out_reg_);
    ov = true;
  }
  out_valid.write(ov);
  // Reconstruction unit: takes the oldest complete window when it is free.
  bool freed = false;
  if (edge_ >= next_pop_) {
    if (!fifo_.empty()) {
      const int occ = occupancy();
      RexSample r;
      rex_reconstruct(p_, f_, fifo_.front().v, fifo_.front().tag, r);
      fifo_.pop_front();
      outq_.emplace_back(edge_ + uint64_t(occ - 1 + kRexLatency), r);
      next_pop_ = edge_ + uint64_t(occ);
      stats_.busy_cycles += uint64_t(occ);
      ++stats_.windows;
      freed = true;
    } else {
      ++stats_.starved_cycles;
    }
  }
  win_free.write(freed);
  // Window assembly: an octet fills its access's eight places.
  if (in_valid.read()) {
    const Octet& o = in.read();
    ++stats_.octets;
    const int vshift = 16 - p_.voxel_bits;
    for (int n = 0; n < 8; ++n) {
      int d[3];
      access_offset(o.access, n, d);
      assembly_.v[window_index(d[0], d[1], d[2])] = int32_t(o.v[n] >> vshift);
    }
    if (o.access == accesses_ - 1) {
      assembly_.tag = o.tag;
      if (int(fifo_.size()) >= p_.windows)
        throw Error(kExitInternal, std::string(name()) + ": window FIFO overflow (the ASQ ignored its credits)");
      fifo_.push_back(assembly_);
      stats_.max_fifo = std::max<uint64_t>(stats_.max_fifo, fifo_.size());
    }
  }
}

void REX::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(win_free, n + ".win_free");
  tf.trace(out_valid, n + ".out_valid");
  if (tf.file()) sc_trace(tf.file(), out_reg_, n + ".out");
}

}  // namespace vrw::rtl::vogue
