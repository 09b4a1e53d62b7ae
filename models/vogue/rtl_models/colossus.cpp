#include "models/vogue/rtl_models/colossus.h"

#include <algorithm>

#include "models/vogue/rtl_models/rex.h"
#include "models/vogue/rtl_models/timing.h"
#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

void ColossusParams::validate(const std::string& who) const {
  check_range(who, "cascade index", index, 0, 3);
  check_range(who, "normal_bits", normal_bits, 4, 16);
  check_range(who, "accum_bits", accum_bits, 8, 24);
  check_range(who, "color_bits", color_bits, 1, accum_bits);
  check_range(who, "ks_bits", ks_bits, 1, accum_bits);
}

COLOSSUS::COLOSSUS(sc_core::sc_module_name name, const ColossusParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  on_clock(&COLOSSUS::tick);
}

void COLOSSUS::configure(const ColossusFrame& f) {
  if (f.spec_pow.size() != 1024) throw param_error(std::string(name()) + ": the power table needs 1024 entries");
  f_ = f;
}

namespace {

bool unit_from_index(const ColossusParams& p_, const ColossusFrame& f_, const int64_t d[3], int64_t out[3]) {
  int64_t w[3];
  for (int a = 0; a < 3; ++a) w[a] = (d[a] * f_.world_scale[size_t(a)]) >> 14;
  const uint64_t len = bit_serial_sqrt(uint64_t(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
  if (len == 0) return false;
  const int64_t one_n = int64_t(1) << p_.normal_bits;
  for (int a = 0; a < 3; ++a) out[a] = (w[a] * one_n) / int64_t(len);
  return true;
}

int64_t clamp_dot(const ColossusParams& p_, const int64_t a[3], const int64_t b[3]) {
  const int64_t d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) >> p_.normal_bits;
  return std::min(int64_t(1) << p_.normal_bits, std::max<int64_t>(0, d));
}

}  // namespace

bool colossus_shade(const ColossusParams& p_, const ColossusFrame& f_, ShadedSample& s) {
  bool lit = false;
  const int NB = p_.normal_bits, AB = p_.accum_bits;
  const int64_t one_n = int64_t(1) << NB, one_a = int64_t(1) << AB;
  const RexSample& r = s.r;
  if (f_.shading && r.mag != 0 && p_.index < f_.num_lights) {
    int64_t n[3], v[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) n[a] = -(r.g[a] * one_n) / r.mag;
    bool have_v = true;
    if (f_.perspective) {
      const int64_t d[3] = {f_.eye_pos[0] - r.tag.P[0], f_.eye_pos[1] - r.tag.P[1], f_.eye_pos[2] - r.tag.P[2]};
      have_v = unit_from_index(p_, f_, d, v);
    } else {
      for (int a = 0; a < 3; ++a) v[a] = f_.view_vec[size_t(a)];
    }
    if (have_v && n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0)
      for (auto& x : n) x = -x;
    const size_t l = size_t(p_.index);
    const int64_t d[3] = {f_.light_pos[l * 3] - r.tag.P[0], f_.light_pos[l * 3 + 1] - r.tag.P[1],
                          f_.light_pos[l * 3 + 2] - r.tag.P[2]};
    int64_t L[3];
    if (unit_from_index(p_, f_, d, L)) {
      lit = true;
      const int64_t I = f_.light_intensity[l];
      s.diff += (I * clamp_dot(p_, n, L)) >> NB;
      int64_t h[3] = {L[0] + v[0], L[1] + v[1], L[2] + v[2]};
      const uint64_t hl = bit_serial_sqrt(uint64_t(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]));
      if (hl != 0) {
        for (auto& x : h) x = (x * one_n) / int64_t(hl);
        const int64_t ndh = clamp_dot(p_, n, h);
        const int64_t sp = f_.spec_pow[size_t((ndh * 1023 + (one_n >> 1)) >> NB)];
        s.spec += (I * sp) >> NB;
      }
    }
  }
  if (!p_.last) return lit;
  // Combination and depth cue (the last unit of the cascade).
  if (!f_.shading) {
    for (int q = 0; q < 3; ++q) s.c[q] = int64_t(s.rgb[q]) << (AB - p_.color_bits);
  } else {
    const int64_t diff = r.mag == 0 ? one_n : s.diff, spec = r.mag == 0 ? 0 : s.spec;
    const int64_t F = f_.ka + ((f_.kd * diff) >> NB);
    const int64_t ks = int64_t(s.ks) << (AB - p_.ks_bits);
    for (int q = 0; q < 3; ++q) {
      const int64_t col = int64_t(s.rgb[q]) << (AB - p_.color_bits);
      s.c[q] = std::min(one_a, ((col * F) >> NB) + ((ks * spec) >> NB));
    }
  }
  if (f_.depth_cue) {
    const int64_t cue = std::min(one_n, std::max<int64_t>(0, r.tag.cue >> (24 - NB)));
    for (int q = 0; q < 3; ++q) s.c[q] = (s.c[q] * cue) >> NB;
  }
  return lit;
}

void COLOSSUS::tick() {
  if (rst.read()) {
    q_.clear();
    out_valid.write(false);
    return;
  }
  ++edge_;
  if (in_valid.read()) {
    ShadedSample s = in.read();
    stats_.lit += colossus_shade(p_, f_, s);
    ++stats_.samples;
    q_.emplace_back(edge_ + uint64_t(kColossusLatency - 1), s);
  }
  bool ov = false;
  if (!q_.empty() && q_.front().first == edge_) {
    out_reg_ = q_.front().second;
    q_.pop_front();
    out.write(out_reg_);
    ov = true;
  }
  out_valid.write(ov);
}

void COLOSSUS::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(out_valid, n + ".out_valid");
  if (tf.file()) sc_trace(tf.file(), out_reg_, n + ".out");
}

}  // namespace vrw::rtl::vogue
