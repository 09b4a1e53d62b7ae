#include "models/cube3/rtl_models/rpc.h"

#include <algorithm>
#include <cmath>

namespace vrw::rtl::cube3 {

void RpcParams::validate(const std::string& who) const {
  if (!is_power_of_two(n) || n < 2 || n > 4096) throw param_error(who + ": the RPC needs a power-of-two leaf count");
  if (accum_bits < 8 || accum_bits > 24) throw param_error(who + ": accum_bits must be 8..24");
  if (depth_frac_bits < 1 || depth_frac_bits > 16) throw param_error(who + ": depth_frac_bits must be 1..16");
}

RPC::RPC(sc_core::sc_module_name name, const RpcParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  L_ = log2_exact(p_.n);
  depth_ = 3 * L_ + 2;
  psat_ = int64_t(p_.accum_bits + 1) << p_.depth_frac_bits;
  mant_.resize(size_t(1) << p_.depth_frac_bits);
  for (size_t f = 0; f < mant_.size(); ++f)
    mant_[f] = std::llround(std::ldexp(std::exp2(-double(f) / double(mant_.size())), p_.accum_bits));
  ring_.resize(size_t(depth_));
  for (auto& r : ring_) {
    r.d.assign(size_t(2 * p_.n), 0);
    r.o.assign(size_t(2 * p_.n), 0);
    for (auto& s : r.s) s.assign(size_t(2 * p_.n), 0);
    r.f.assign(size_t(2 * p_.n), 0);
  }
  stage_ctx_.assign(size_t(depth_), -1);
  px_ = LaneVec<int32_t>(4);
  px_rgba.initialize(px_);
  on_clock(&RPC::tick);
}

// Stage st of the pipeline on ray r. Stage 0 is the input register (leaves
// loaded by tick); 1..L up-sweep of depths; L+1..2L down-sweep of prefix
// depths; 2L+1 leaf terms; 2L+2..3L+1 up-sweep of sums / values.
void RPC::stage(Ray& r, int st) {
  const int N = p_.n, L = L_;
  const bool comp = f_.scheme == RpcScheme::kComposite;
  if (st >= 1 && st <= L) {
    if (!comp) return;
    const int lvl = L - st;  // compute level lvl from level lvl+1
    for (int i = 1 << lvl; i < (2 << lvl); ++i) r.d[size_t(i)] = sat(r.d[size_t(2 * i)] + r.d[size_t(2 * i + 1)]);
  } else if (st >= L + 1 && st <= 2 * L) {
    if (!comp) return;
    const int lvl = st - L - 1;  // children of level lvl get their prefix depth
    if (lvl == 0) r.o[1] = 0;
    for (int i = 1 << lvl; i < (2 << lvl); ++i) {
      r.o[size_t(2 * i)] = r.o[size_t(i)];
      r.o[size_t(2 * i + 1)] = sat(r.o[size_t(i)] + r.d[size_t(2 * i)]);
    }
  } else if (st == 2 * L + 1) {
    if (!comp) return;
    const int AB = p_.accum_bits;
    const int64_t one = int64_t(1) << AB;
    for (int k = 0; k < N; ++k) {
      const size_t i = size_t(N + k);
      const int64_t tau = r.d[i], O = r.o[i], e0 = E(O);
      // r.f holds the leaf's valid bit; tau already 0 for leaves outside.
      if (!r.f[i] || tau == 0 || one - e0 >= f_.ert) {
        if (r.f[i] && tau > 0) r.terminated = true;
        for (int q = 0; q < 4; ++q) r.s[q][i] = 0;
        continue;
      }
      const int64_t w = e0 - E(sat(O + tau));
      for (int q = 0; q < 3; ++q) r.s[q][i] = (w * r.s[q][i] + (one >> 1)) >> AB;
      r.s[3][i] = w;
    }
  } else if (st >= 2 * L + 2 && st <= 3 * L + 1) {
    const int lvl = 3 * L + 1 - st;
    for (int i = 1 << lvl; i < (2 << lvl); ++i) {
      const size_t a = size_t(2 * i), b = size_t(2 * i + 1), o = size_t(i);
      switch (f_.scheme) {
        case RpcScheme::kComposite:
          for (int q = 0; q < 4; ++q) r.s[q][o] = r.s[q][a] + r.s[q][b];
          break;
        case RpcScheme::kMip:
          r.s[0][o] = std::max(r.s[0][a], r.s[0][b]);
          break;
        case RpcScheme::kWeightedSum:
          r.s[0][o] = r.s[0][a] + r.s[0][b];
          break;
        case RpcScheme::kFirstOpaque:
        case RpcScheme::kLastOpaque: {
          const bool front = f_.scheme == RpcScheme::kFirstOpaque;
          const size_t pick = front ? (r.f[a] ? a : b) : (r.f[b] ? b : a);
          for (int q = 0; q < 3; ++q) r.s[q][o] = r.s[q][pick];
          break;
        }
      }
      if (!comp) r.f[o] = r.f[a] | r.f[b];
    }
  }
}

void RPC::tick() {
  if (rst.read()) {
    std::fill(stage_ctx_.begin(), stage_ctx_.end(), -1);
    px_valid.write(false);
    return;
  }
  // Advance the pipeline registers: the context at the last stage leaves.
  const int out_ctx = stage_ctx_[size_t(depth_ - 1)];
  for (int st = depth_ - 1; st > 0; --st) stage_ctx_[size_t(st)] = stage_ctx_[size_t(st - 1)];
  stage_ctx_[0] = -1;
  // Output register: the root of the ray that completed the last sweep (read
  // before its context is reused for the incoming ray).
  bool valid = false;
  if (out_ctx >= 0) {
    const Ray& r = ring_[size_t(out_ctx)];
    const int64_t one = int64_t(1) << p_.accum_bits;
    int64_t px[4] = {0, 0, 0, 0};
    const bool found = r.f[1] != 0;
    switch (f_.scheme) {
      case RpcScheme::kComposite:
        for (int q = 0; q < 4; ++q) px[q] = std::min(one, r.s[q][1]);
        break;
      case RpcScheme::kMip:
        if (found) px[0] = px[1] = px[2] = r.s[0][1], px[3] = one;
        break;
      case RpcScheme::kWeightedSum: {
        const unsigned __int128 x = ((unsigned __int128)uint64_t(r.s[0][1]) * r.xs) >> 32;
        px[0] = px[1] = px[2] = int64_t(std::min<unsigned __int128>((unsigned __int128)one, x));
        px[3] = one;
        break;
      }
      case RpcScheme::kFirstOpaque:
      case RpcScheme::kLastOpaque:
        if (found) px[0] = r.s[0][1], px[1] = r.s[1][1], px[2] = r.s[2][1], px[3] = one;
        break;
    }
    for (int q = 0; q < 4; ++q) px_[size_t(q)] = int32_t(px[q]);
    root_depth_ = r.d[1];
    for (int q = 0; q < 4; ++q) root_c_[q] = r.s[q][1];
    root_found_ = found;
    px_rgba.write(px_);
    px_plane.write(r.plane);
    px_ray.write(r.ray);
    ++stats_.pixels;
    if (r.terminated) ++stats_.terminated;
    valid = true;
  }
  if (in_valid.read()) {
    // A free context: the one that just left (or any not in flight).
    int ctx = out_ctx;
    if (ctx < 0) {
      std::vector<bool> used(size_t(depth_), false);
      for (int c : stage_ctx_)
        if (c >= 0) used[size_t(c)] = true;
      for (int c = 0; c < depth_; ++c)
        if (!used[size_t(c)]) {
          ctx = c;
          break;
        }
    }
    Ray& r = ring_[size_t(ctx)];
    const auto& lv = in_leaf.read();
    check_lanes(lv, size_t(p_.n), name());
    r.plane = in_plane.read();
    r.ray = in_ray.read();
    r.terminated = false;
    r.xs = f_.perspective ? (f_.xray_scale_ref * uint64_t(in_len.read()) + (uint64_t(1) << 15)) >> 16 : f_.xray_scale;
    const int N = p_.n;
    const bool comp = f_.scheme == RpcScheme::kComposite;
    for (int k = 0; k < N; ++k) {
      const Leaf& lf = lv[size_t(k)];
      const size_t i = size_t(N + k);
      r.f[i] = 0;
      for (int q = 0; q < 4; ++q) r.s[q][i] = 0;
      r.d[i] = 0;
      if (comp) {
        r.f[i] = lf.valid;  // the composite sweep keeps the valid bit at the leaves
        r.d[i] = lf.valid ? lf.tau : 0;
        for (int q = 0; q < 3; ++q) r.s[q][i] = lf.c[q];
      } else if (!lf.valid) {
        continue;
      } else if (f_.scheme == RpcScheme::kMip || f_.scheme == RpcScheme::kWeightedSum) {
        r.s[0][i] = lf.value;
        r.f[i] = 1;
      } else if (lf.opaque) {
        for (int q = 0; q < 3; ++q) r.s[q][i] = lf.c[q];
        r.f[i] = 1;
      }
    }
    stage_ctx_[0] = ctx;
  }
  // Every stage holding a ray does its level's work this clock.
  bool active = false;
  for (int st = 1; st < depth_; ++st)
    if (stage_ctx_[size_t(st)] >= 0) {
      stage(ring_[size_t(stage_ctx_[size_t(st)])], st);
      active = true;
    }
  if (active || stage_ctx_[0] >= 0) ++stats_.cycles_active;
  px_valid.write(valid);
}

void RPC::trace(vrw::sc::VcdTrace& tf) {
  const std::string n = name();
  tf.trace(in_valid, n + ".in_valid");
  tf.trace(in_plane, n + ".in_plane");
  tf.trace(in_ray, n + ".in_ray");
  tf.trace(px_valid, n + ".px_valid");
  tf.trace(px_plane, n + ".px_plane");
  tf.trace(px_ray, n + ".px_ray");
  trace_lanes(tf, px_, n + ".px_rgba");
  tf.trace(root_depth_, n + ".root.depth");
  tf.trace(root_c_[0], n + ".root.r");
  tf.trace(root_c_[1], n + ".root.g");
  tf.trace(root_c_[2], n + ".root.b");
  tf.trace(root_c_[3], n + ".root.a");
  tf.trace(root_found_, n + ".root.found");
}

}  // namespace vrw::rtl::cube3
