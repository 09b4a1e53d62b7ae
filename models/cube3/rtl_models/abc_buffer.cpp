#include "models/cube3/rtl_models/abc_buffer.h"
#include "models/cube3/rtl_models/lane_stage.h"

#include <algorithm>

namespace vrw::rtl::cube3 {

void AbcParams::validate(const std::string& who) const {
  if (n < 2) throw param_error(who + ": n must be at least 2");
  if (max_rays < 3) throw param_error(who + ": the ABC buffers need at least 3 rays per plane");
  if (voxel_bits < 1 || voxel_bits > 16) throw param_error(who + ": voxel_bits must be 1..16");
  if (grad_bits < 2 || grad_bits > voxel_bits + 2) throw param_error(who + ": grad_bits must be 2..voxel_bits+2");
  if (pos_frac_bits < 1 || pos_frac_bits > 30) throw param_error(who + ": pos_frac_bits must be 1..30");
}

ABCBuffer::ABCBuffer(sc_core::sc_module_name name, const AbcParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  store_.assign(size_t(3) * size_t(p_.max_rays) * size_t(p_.n), 0);
  smp_ = LaneVec<uint16_t>(size_t(p_.n));
  gu_ = gw_ = gm_ = LaneVec<int32_t>(size_t(p_.n));
  out_sample.initialize(smp_);
  out_gu.initialize(gu_);
  out_gw.initialize(gw_);
  out_gm.initialize(gm_);
  on_clock(&ABCBuffer::tick);
}

void ABCBuffer::configure(const AbcFrame& f) {
  if (f.samples != 6 && f.samples != 10 && f.samples != 12)
    throw param_error(std::string(name()) + ": gradient estimator of " + std::to_string(f.samples) +
                      " samples; the ABC stage has 6, 10 or 12");
  if (f.perspective && int(f.rs.size()) != p_.n)
    throw param_error(std::string(name()) + ": the reciprocal-spread table needs n entries");
  if (f.rays < 3 || f.rays > p_.max_rays)
    throw param_error(std::string(name()) + ": " + std::to_string(f.rays) +
                      " rays per plane do not fit the ABC buffers (max " + std::to_string(p_.max_rays) + ")");
  f_ = f;
}

void ABCBuffer::tick() {
  if (rst.read()) {
    out_valid.write(false);
    return;
  }
  bool valid = false;
  if (in_valid.read()) {
    const int p = in_plane.read(), ia = in_ray.read(), n = p_.n;
    const auto& s = in_sample.read();
    if (ia < 0 || ia >= f_.rays) throw Error(kExitInternal, std::string(name()) + ": ray index outside the plane");
    std::copy(s.v.begin(), s.v.end(), store_.begin() + (((p % 3 + 3) % 3) * p_.max_rays + ia) * n);
    const int b = p - 1, r = ia - 1;
    if (b > f_.first_plane && r >= 1) {
      const uint16_t* mid = ray(b, r);
      // s(d, e, k): plane b+d, ray r+e, sample k (0 beyond the ray's ends).
      const uint16_t* nb[3][3];
      for (int d = -1; d <= 1; ++d)
        for (int e = -1; e <= 1; ++e) nb[d + 1][e + 1] = ray(b + d, r + e);
      auto s = [&](int d, int e, int k) -> int64_t { return k < 0 || k >= n ? 0 : nb[d + 1][e + 1][k]; };
      auto Du = [&](int d, int k) { return s(d, 1, k) - s(d, -1, k); };
      auto Dw = [&](int e, int k) { return s(1, e, k) - s(-1, e, k); };
      auto Dr = [&](int d, int e, int k) { return s(d, e, k + 1) - s(d, e, k - 1); };
      const int F = p_.pos_frac_bits, gshift = p_.voxel_bits + 2 - p_.grad_bits;
      const int64_t gmax = (int64_t(1) << (p_.grad_bits - 1)) - 1, half = int64_t(1) << (F - 1);
      auto fin = [&](int64_t G, int a) {
        const int64_t x = std::min(gmax, std::max(-gmax, G >> gshift));
        return int32_t((x * f_.ax[size_t(a)] + 8192) >> 14);
      };
      const int64_t a = int64_t(f_.col0) + r;
      const int64_t DUr = f_.perspective ? f_.DU0 + ((a * f_.KAP) >> 16) : f_.DU;
      const int64_t DWr = f_.perspective ? f_.DW0 + ((int64_t(b) * f_.KAP) >> 16) : f_.DW;
      for (int k = 0; k < n; ++k) {
        int64_t gu, gw, gr;
        if (f_.samples == 10) {
          gu = (2 * Du(0, k) + Du(-1, k) + Du(1, k) + 2) >> 2;
          gw = (2 * Dw(0, k) + Dw(-1, k) + Dw(1, k) + 2) >> 2;
          gr = Dr(0, 0, k);
        } else if (f_.samples == 12) {
          gu = (Du(-1, k) + Du(1, k) + Du(0, k - 1) + Du(0, k + 1) + 2) >> 2;
          gw = (Dw(-1, k) + Dw(1, k) + Dw(0, k - 1) + Dw(0, k + 1) + 2) >> 2;
          gr = (Dr(-1, 0, k) + Dr(1, 0, k) + Dr(0, -1, k) + Dr(0, 1, k) + 2) >> 2;
        } else {
          gu = Du(0, k), gw = Dw(0, k), gr = Dr(0, 0, k);
        }
        if (f_.perspective) {
          gu = (gu * f_.rs[size_t(k)] + 8192) >> 14;
          gw = (gw * f_.rs[size_t(k)] + 8192) >> 14;
        }
        const int64_t gm = gr - ((DUr * gu + DWr * gw + half) >> F);
        smp_[size_t(k)] = mid[k];
        gu_[size_t(k)] = fin(gu, 0);
        gw_[size_t(k)] = fin(gw, 1);
        gm_[size_t(k)] = fin(gm, 2);
      }
      const size_t l = size_t(lane_);
      l_s_ = smp_[l], l_gu_ = gu_[l], l_gw_ = gw_[l], l_gm_ = gm_[l];
      out_sample.write(smp_);
      out_gu.write(gu_);
      out_gw.write(gw_);
      out_gm.write(gm_);
      out_plane.write(b);
      out_ray.write(r);
      valid = true;
    }
  }
  out_valid.write(valid);
}

void ABCBuffer::trace(vrw::sc::VcdTrace& tf, int lane, bool wide) {
  const std::string l = trace_lane_stage(tf, *this, lane, p_.n, lane_);
  const std::string n = name();
  tf.trace(in_plane, n + ".in_plane");
  tf.trace(in_ray, n + ".in_ray");
  if (wide) {
    trace_lanes(tf, smp_, n + ".out_sample");
    trace_lanes(tf, gu_, n + ".out_gu");
    trace_lanes(tf, gw_, n + ".out_gw");
    trace_lanes(tf, gm_, n + ".out_gm");
  }
  tf.trace(l_s_, l + ".sample");
  tf.trace(l_gu_, l + ".gu");
  tf.trace(l_gw_, l + ".gw");
  tf.trace(l_gm_, l + ".gm");
}

}  // namespace vrw::rtl::cube3
