#include "reference/hybrid/hybrid.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "reference/error.h"
#include "reference/hybrid/abc.h"
#include "reference/hybrid/leap.h"
#include "reference/hybrid/prp.h"
#include "reference/hybrid/rpc.h"
#include "reference/hybrid/shader.h"
#include "reference/hybrid/trilin.h"
#include "reference/image_order_fixed.h"  // isqrt64
#include "reference/parallel.h"

namespace vrw {

Image hybrid_fixed_to_image(const BaseImageFixed& px, Projection proj, const HybridFixedConfig& cfg) {
  Image img(px.width, px.height);
  const double one_a = double(int64_t(1) << cfg.accum_bits);
  const double s = proj == Projection::kMip ? 1.0 / double((1 << cfg.voxel_bits) - 1) : 1.0 / one_a;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    for (int q = 0; q < 3; ++q) img.rgba[i + q] = float(double(px.rgba[i + q]) * s);
    img.rgba[i + 3] = float(double(px.rgba[i + 3]) / one_a);
  }
  return img;
}

namespace {

// Bits set in x. (__builtin_popcountll is a library call on baseline x86-64,
// which has no popcnt instruction.)
inline int popcount64(uint64_t x) {
  x -= (x >> 1) & 0x5555555555555555ULL;
  x = (x & 0x3333333333333333ULL) + ((x >> 2) & 0x3333333333333333ULL);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return int((x * 0x0101010101010101ULL) >> 56);
}

struct Band {
  long long rays = 0, samples = 0, skipped = 0, ert = 0, trilin = 0;
};

// Data-box mask of ray (a, b), exact in integers: position*S*2^F of sample k.
struct MaskFixed {
  int64_t ua = 0, wb = 0, du = 0, dw = 0, umax = 0, wmax = 0;
  bool inside(int k) const {
    const int64_t u = ua + k * du, w = wb + k * dw;
    return u >= 0 && u <= umax && w >= 0 && w <= wmax;
  }
};

struct Frame {
  const Volume& vol;
  const HybridParams& p;
  Camera cam;
  HybridGeometry g;
  bool composite, needs_shade;
  explicit Frame(const Volume& v, const HybridParams& hp)
      : vol(v),
        p(hp),
        cam(v, hp.render.view),
        g(make_hybrid_geometry(v, cam, hp.ray_oversample, hp.slice_samples, hp.fixed.pos_frac_bits)) {
    composite = p.render.projection == Projection::kComposite;
    needs_shade =
        composite || p.render.projection == Projection::kFirstOpaque || p.render.projection == Projection::kLastOpaque;
  }
};

// ---- bit-accurate path ----------------------------------------------------
struct FixedPath {
  const Frame& fr;
  HybridShaderFixed sh;
  RpcFixed rpc;
  AbcFixedConsts ac;
  std::vector<int64_t> ws;
  std::vector<uint8_t> vi_live;  // value bins with any non-zero tau (composite) / opaque entry

  explicit FixedPath(const Frame& f)
      : fr(f),
        sh(f.vol, f.p, f.g, f.cam),
        rpc(f.p.render.projection, f.p.fixed.accum_bits, f.p.fixed.depth_frac_bits, f.p.render.ert_threshold,
            xray_scale(f)),
        ac(abc_fixed_consts(f.g, f.vol, f.p.fixed.voxel_bits, f.p.fixed.grad_bits, f.p.abc_samples)),
        ws(trilin_ray_weights(f.g.S, f.p.fixed.weight_bits)) {
    const int gb = sh.cfg.lut_grad_bits, nv = 1 << sh.cfg.lut_value_bits;
    vi_live.assign(size_t(nv), 0);
    for (int vi = 0; vi < nv; ++vi)
      for (int gi = 0; gi < (1 << gb); ++gi) {
        const size_t li = (size_t(vi) << gb) | size_t(gi);
        if (f.composite ? sh.tau[li] != 0 : sh.opaque[li] != 0) vi_live[size_t(vi)] = 1;
      }
    const int64_t tau_max = (int64_t(1) << sh.cfg.tau_bits) - 1;
    if (((tau_max * sh.len) >> 16) < sh.psat)
      throw param_error("hybrid: samples too short for tau_bits (raise tau_bits or lower slice samples)");
  }
  // Perspective: the weighted-sum scale per reference length; per ray
  // XS = (XSREF*LEN + 2^15) >> 16 (hybrid.h).
  static uint64_t xray_scale_ref(const Frame& f) {
    const int V = f.p.fixed.voxel_bits, AB = f.p.fixed.accum_bits;
    const double ref = std::min({f.vol.spacing[0], f.vol.spacing[1], f.vol.spacing[2]});
    return uint64_t(std::llround(std::ldexp(
        f.p.render.xray_gain * ref / f.cam.diagonal() * double(int64_t(1) << AB) / double((1 << V) - 1), 32)));
  }
  static uint64_t xray_scale(const Frame& f) {
    const int V = f.p.fixed.voxel_bits, AB = f.p.fixed.accum_bits;
    return uint64_t(std::llround(std::ldexp(
        f.p.render.xray_gain * f.g.sample_length / f.cam.diagonal() * double(int64_t(1) << AB) / double((1 << V) - 1),
        32)));
  }

  void band(int y0, int y1, BeamBuffer& buf, BaseImageFixed& base, Band& st) const {
    const HybridGeometry& g = fr.g;
    const int R = g.plane_rays(), K = g.K, S = g.S, W = sh.cfg.weight_bits, V = sh.cfg.voxel_bits;
    AbcBuffers<int32_t> abc;
    const int Bd = g.border();
    abc.init(Bd, R, K, abc_plane_stride(K), 1);
    std::vector<int32_t> tmp;
    // Scanline yy (base-image row) is counted by the band that a sequential
    // pass would fetch it in: its own rows, plus the borders of the first/last band.
    const int Hh = g.height();
    auto plane = [&](int yy, std::vector<int32_t>& dst) {
      const bool count = (yy >= y0 && yy < y1) || (yy < y0 && y0 == 0) || (yy >= y1 && y1 == Hh);
      const int b = g.b_min + yy;
      trilin_plane_fixed(g, buf, b, count, V, W, ws, tmp, dst);
      if (count) st.trilin += int64_t(R) * K;
    };
    for (int d = -Bd; d < Bd; ++d) plane(y0 + d, abc.planes[size_t(Bd + d)]);
    std::vector<RpcLeaf> leaves(static_cast<size_t>(K));
    std::vector<int64_t> lf(size_t(g.n[2])), ls(size_t(g.n[2]));
    RpcScratch scratch;
    const bool persp = g.perspective;
    RpcFixed rpc_ray = rpc;  // perspective: carries the ray's own x-ray scale
    const RpcFixed& rpc_use = persp ? rpc_ray : rpc;
    const uint64_t xs_ref = persp ? xray_scale_ref(fr) : 0;
    HybridShaderFixed::Ray ray;
    const int64_t unit = (int64_t(1) << g.F) / g.B * S;  // 2^F*S/B
    const bool gouraud = fr.p.shading_model == HybridShading::kGouraud && S > 1;
    const bool shading = fr.p.render.shading;
    const int64_t one_n = int64_t(1) << sh.cfg.normal_bits;
    for (int y = y0; y < y1; ++y) {
      const int b = g.b_min + y;
      plane(y + Bd, abc.incoming());
      const int64_t DWb = g.ray_DW(b);
      for (int a = g.a_min; a <= g.a_max; ++a) {
        const int ia = a - g.a_min + Bd;
        const int32_t* s = &abc.plane(0)[size_t(ia) * abc.ray_stride];
        const int64_t DUa = g.ray_DU(a);  // DU, DW for parallel views
        MaskFixed mk{a * unit, b * unit, DUa, DWb, int64_t(g.n[0] - 1) * S << g.F, int64_t(g.n[1] - 1) * S << g.F};
        if (persp) {
          sh.ray_setup(DUa, DWb, ray);
          rpc_ray.xray_scale = (xs_ref * uint64_t(ray.len) + (uint64_t(1) << 15)) >> 16;
        }
        auto gradient = [&](int k, int64_t gr[3]) {
          if (persp)
            abc_gradient_fixed_ray(abc, ac, ia, k, DUa, DWb, gr);
          else
            abc_gradient_fixed(abc, ac, ia, k, gr);
        };
        auto shade = [&](const int64_t gr[3], uint64_t mag, int64_t& f, int64_t& sp) {
          if (persp)
            sh.light(gr, mag, ray.V, ray.H, f, sp);
          else
            sh.light(gr, mag, f, sp);
        };
        auto light_at = [&](int k, int64_t& f, int64_t& sp) {
          if (!shading) {
            f = one_n, sp = 0;
            return;
          }
          int64_t gr[3];
          gradient(k, gr);
          shade(gr, isqrt64(uint64_t(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2])), f, sp);
        };
        if (gouraud && fr.needs_shade)
          for (int t = 0; t < g.n[2]; ++t) light_at(t * S, lf[size_t(t)], ls[size_t(t)]);
        int valid = 0;
        for (int k = 0; k < K; ++k) {
          RpcLeaf& L = leaves[size_t(k)];
          L = RpcLeaf{};
          L.valid = mk.inside(k);
          if (!L.valid) continue;
          ++valid;
          L.value = s[k];
          if (!fr.needs_shade || !vi_live[size_t(s[k] >> (V - sh.cfg.lut_value_bits))]) continue;
          int64_t gr[3];
          gradient(k, gr);
          const uint64_t mag = isqrt64(uint64_t(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]));
          const size_t li = sh.lut_index(s[k], mag);
          L.tau = persp ? sh.sample_tau(li, ray.len) : sh.sample_tau(li);
          L.opaque = sh.opaque[li] != 0;
          if (fr.composite ? L.tau == 0 : !L.opaque) continue;
          int64_t f, sp;
          if (gouraud) {
            const int t = k / S, ss = k % S;
            f = ss == 0 ? lf[size_t(t)] : trilin_lerp(lf[size_t(t)], lf[size_t(t) + 1], ws[size_t(ss)], W);
            sp = ss == 0 ? ls[size_t(t)] : trilin_lerp(ls[size_t(t)], ls[size_t(t) + 1], ws[size_t(ss)], W);
          } else if (shading) {
            shade(gr, mag, f, sp);
          } else {
            f = one_n, sp = 0;
          }
          sh.colour(s[k], f, sp, L.c);
        }
        const RpcPixel px = fr.p.rpc_order == RpcOrder::kTree ? rpc_tree_fixed(rpc_use, leaves.data(), K, scratch)
                                                              : rpc_sequential_fixed(rpc_use, leaves.data(), K);
        if (valid) ++st.rays;
        st.samples += valid;
        st.ert += px.terminated;
        int64_t* o = &base.rgba[(size_t(y) * base.width + size_t(a - g.a_min)) * 4];
        for (int q = 0; q < 4; ++q) o[q] = px.rgba[q];
      }
      abc.advance();
    }
  }
};

// ---- float path -------------------------------------------------------------
struct FloatPath {
  const Frame& fr;
  HybridShaderFloat sh;
  AbcFloatConsts ac;
  double xs, xs_ref;
  const HybridLeap* leap;  // exact empty-space leaping (leap.h), or none
  FloatPath(const Frame& f, HybridShaderFloat shader, const HybridLeap* lp)
      : fr(f),
        sh(std::move(shader)),
        ac(abc_float_consts(f.g, f.vol, f.p.abc_samples)),
        xs(f.p.render.xray_gain * f.g.sample_length / f.cam.diagonal()),
        xs_ref(f.p.render.xray_gain * std::min({f.vol.spacing[0], f.vol.spacing[1], f.vol.spacing[2]}) /
               f.cam.diagonal()),
        leap(lp) {}

  // One scanline's rays in lockstep, sample row by sample row (k), as the
  // slice-major planes and live bits are laid out: each ray keeps its own
  // front-to-back accumulator (RpcFloatAccum, the order rpc_sequential_float
  // composites in), and per row a word of 64 rays says which are in their data
  // box, live (leap.h) and not yet stopped.
  struct RayState {
    int k0 = 0, k1 = 0;  // the samples inside the data box
    double du = 0;
    HybridShaderFloat::Ray ray;     // perspective
    double lf[2] = {}, ls[2] = {};  // Gouraud: light at slice samples t, t+1
    bool cut = false;
  };

  void band(int y0, int y1, BeamBuffer& buf, Image& base, Band& st) const {
    const HybridGeometry& g = fr.g;
    const int R = g.plane_rays(), K = g.K, S = g.S, nm = g.n[2];
    AbcBuffers<float> abc;
    const int Bd = g.border();  // border rays (and, with gradients, scanlines) of the ABC neighbourhood
    // Without gradients no sample reads another scanline: the ring holds the
    // current plane alone, made chunk by chunk just before its rows composite
    // (no planes primed at a band's start).
    const int Bp = sh.uses_gradient ? Bd : 0;
    abc.init(Bp, R, K, 1, abc_plane_stride(R));                  // slice-major (trilin.h)
    std::vector<std::vector<uint64_t>> live(abc.planes.size());  // per plane slot: live slice samples (trilin.h)
    const int Wr = (R + 63) / 64;
    const std::vector<uint64_t> all_live(size_t(Wr), ~uint64_t(0));
    std::vector<float> tmp;
    // Scanline yy (base-image row) is counted by the band that a sequential
    // pass would fetch it in: its own rows, plus the borders of the first/last band.
    const int Hh = g.height();
    auto plane = [&](int yy, std::vector<float>& dst, int t0 = 0, int t1 = -1) {
      const bool count = (yy >= y0 && yy < y1) || (yy < y0 && y0 == 0) || (yy >= y1 && y1 == Hh);
      const int b = g.b_min + yy;
      trilin_plane_float(g, buf, b, count, tmp, dst, leap, leap ? &live[size_t(&dst - abc.planes.data())] : nullptr, t0,
                         t1);
      if (count && t0 == 0) st.trilin += int64_t(R) * K;
    };
    for (int d = -Bp; d < Bp; ++d) plane(y0 + d, abc.planes[size_t(Bp + d)]);
    if (Bp == 0 && y0 > 0)  // hold the beams of the scanline above, which the band above fetched and counted
      for (int t = 0; t < nm; ++t) {
        const uint16_t *top, *bot;
        float fw;
        buf.rows(t, trilin_row(g, g.b_min + y0 - 1, t, fw), false, top, bot);
      }
    const bool gouraud = fr.p.shading_model == HybridShading::kGouraud && S > 1;
    const bool shading = fr.p.render.shading;
    // Compositing of parallel views where no sample reads its gradient: the
    // common unshaded case, with classify()'s flags known.
    const bool plain = fr.composite && !g.perspective && !sh.uses_gradient && !gouraud;
    const bool persp = g.perspective;
    const Projection proj = fr.p.render.projection;
    const float ert = float(fr.p.render.ert_threshold);
    const size_t nR = size_t(R), nK = size_t(K) + 2, nW = size_t(Wr);
    std::vector<RayState> rays(nR);
    std::vector<RpcFloatAccum> accs(nR);  // apart from RayState: the compositing loop's working set stays in L1
    std::vector<int> start_head(nK), start_list(nR), end_head(nK), end_list(nR);
    std::vector<uint64_t> inrange(nW), active(nW), pending(nW);
    for (int y = y0; y < y1; ++y) {
      const int b = g.b_min + y;
      const double dwb = g.ray_dw(b);
      const std::vector<float>& pl = abc.plane(0);
      const size_t ks = size_t(abc.sample_stride);
      auto gradient = [&](const RayState& r, int ia, int k, double gr[3]) {
        if (persp)
          abc_gradient_float_ray(abc, ac, ia, k, r.du, dwb, gr);
        else
          abc_gradient_float(abc, ac, ia, k, gr);
      };
      auto shade = [&](const RayState& r, const double gr[3], double mag, double& f, double& sp) {
        if (persp)
          sh.light(gr, mag, r.ray.V, r.ray.H, f, sp);
        else
          sh.light(gr, mag, f, sp);
      };
      auto light_at = [&](const RayState& r, int ia, int k, double& f, double& sp) {
        if (!shading) {
          f = 1, sp = 0;
          return;
        }
        double gr[3];
        gradient(r, ia, k, gr);
        shade(r, gr, std::sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]), f, sp);
      };
      // Classification (and, with colour, shading) of live sample k of ray ia.
      auto classify = [&](const RayState& r, int ia, int k, RpcLeafFloat& L, bool colour) {
        const float v = pl[size_t(k) * ks + size_t(ia)];
        L.value = v;
        if (!fr.needs_shade || v < sh.zero_below) return;
        const HybridShaderFloat::Sample cs = sh.sample(v);  // every table at one index
        if (cs.opacity <= 0) return;
        double gr[3] = {0, 0, 0}, mag = 0;  // read only when some sample uses its gradient
        if (sh.uses_gradient) {
          gradient(r, ia, k, gr);
          mag = std::sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]);
        }
        const double a_raw = sh.grad_opacity_unit ? cs.opacity : sh.raw_alpha(v, mag);
        if (a_raw <= 0) return;
        L.opaque = a_raw >= sh.opaque_threshold;
        if (!fr.composite && !L.opaque) return;
        // The sample-length correction: per ray in perspective; for parallel
        // views from the corrected table when the opacity is the TF's alone.
        L.alpha = persp                  ? float(HybridShaderFloat::step_alpha(a_raw, r.ray.alpha_exp))
                  : sh.grad_opacity_unit ? cs.alpha
                                         : float(sh.step_alpha(a_raw));
        if (!colour) return;
        double f, sp;
        if (gouraud) {
          const double x = double(k % S) / S;
          f = x == 0 ? r.lf[0] : r.lf[0] + (r.lf[1] - r.lf[0]) * x;
          sp = x == 0 ? r.ls[0] : r.ls[0] + (r.ls[1] - r.ls[0]) * x;
        } else if (shading) {
          shade(r, gr, mag, f, sp);
        } else {
          f = 1, sp = 0;
        }
        sh.colour(cs, f, sp, L.c);
      };
      std::fill(start_head.begin(), start_head.end(), 0);
      std::fill(end_head.begin(), end_head.end(), 0);
      long long in_range = 0;  // the scanline's samples inside the data box
      for (int a = g.a_min; a <= g.a_max; ++a) {
        const int ia = a - g.a_min + Bd;
        RayState& r = rays[size_t(ia)];
        r.cut = false;       // (the other fields are set below before they are read)
        r.du = g.ray_du(a);  // du, dw for parallel views
        double xs_ray = xs;
        if (persp) {
          sh.ray_setup(r.du, dwb, r.ray);
          xs_ray = xs_ref * r.ray.alpha_exp;
        }
        accs[size_t(ia)] = RpcFloatAccum(proj, ert, xs_ray);
        hybrid_data_box(g, a, b, r.du, dwb, r.k0, r.k1);
        in_range += r.k1 - r.k0;
        if (r.k1 > r.k0) {
          ++st.rays;
          ++start_head[size_t(r.k0) + 1];
          ++end_head[size_t(r.k1) + 1];
        }
      }
      // Rays by the row they enter and leave their data box at (counting sort).
      for (int k = 0; k <= K; ++k) start_head[size_t(k) + 1] += start_head[size_t(k)];
      for (int k = 0; k <= K; ++k) end_head[size_t(k) + 1] += end_head[size_t(k)];
      {
        std::vector<int> sp(start_head.begin(), start_head.end() - 1), ep(end_head.begin(), end_head.end() - 1);
        for (int ia = Bd; ia < Bd + g.width(); ++ia) {
          const RayState& r = rays[size_t(ia)];
          if (r.k1 <= r.k0) continue;
          start_list[size_t(sp[size_t(r.k0)]++)] = ia;
          end_list[size_t(ep[size_t(r.k1)]++)] = ia;
        }
      }
      std::fill(inrange.begin(), inrange.end(), 0);
      std::fill(active.begin(), active.end(), 0);
      std::fill(pending.begin(), pending.end(), 0);
      auto set = [](std::vector<uint64_t>& m, int ia) { m[size_t(ia >> 6)] |= uint64_t(1) << (ia & 63); };
      auto clear = [](std::vector<uint64_t>& m, int ia) { m[size_t(ia >> 6)] &= ~(uint64_t(1) << (ia & 63)); };
      const std::vector<uint64_t>* lv = leap ? &live[abc.slot(0)] : nullptr;
      long long taken = 0;
      auto row = [&](int k) {
        for (int e = end_head[size_t(k)]; e < end_head[size_t(k) + 1]; ++e) {
          clear(inrange, end_list[size_t(e)]);
          clear(active, end_list[size_t(e)]);
          clear(pending, end_list[size_t(e)]);
        }
        const int t = k / S;
        for (int e = start_head[size_t(k)]; e < start_head[size_t(k) + 1]; ++e) {
          const int ia = start_list[size_t(e)];
          set(inrange, ia);
          set(active, ia);
          RayState& r = rays[size_t(ia)];
          if (gouraud && fr.needs_shade) light_at(r, ia, t * S, r.lf[1], r.ls[1]);  // shifted into lf[0] below
        }
        // Gouraud: each ray holds the light at its slice samples t and t+1; at a
        // slice boundary every ray moves on, a ray entering mid-slice starts there.
        auto advance_light = [&](int ia) {
          RayState& r = rays[size_t(ia)];
          r.lf[0] = r.lf[1], r.ls[0] = r.ls[1];
          if (t + 1 < nm) light_at(r, ia, (t + 1) * S, r.lf[1], r.ls[1]);
        };
        if (gouraud && fr.needs_shade) {
          if (k % S == 0) {
            for (int w = 0; w < Wr; ++w)
              for (uint64_t m = inrange[size_t(w)]; m; m &= m - 1) advance_light(w * 64 + __builtin_ctzll(m));
          } else {
            for (int e = start_head[size_t(k)]; e < start_head[size_t(k) + 1]; ++e)
              advance_light(start_list[size_t(e)]);
          }
        }
        const uint64_t* L = lv ? &(*lv)[size_t(t) * Wr] : all_live.data();
        for (int w = 0; w < Wr; ++w) {
          const uint64_t in = inrange[size_t(w)];
          if (!in) continue;
          const uint64_t lin = in & L[w];
          taken += popcount64(lin);  // (dead = in-range - taken, the in-range count is the rays' k1 - k0)
          // Rays stopped by ERT at an earlier row: did the cut remove anything?
          for (uint64_t m = lin & pending[size_t(w)]; m; m &= m - 1) {
            const int ia = w * 64 + __builtin_ctzll(m);
            RayState& r = rays[size_t(ia)];
            RpcLeafFloat lf;
            classify(r, ia, k, lf, false);
            if (lf.alpha > 0) {
              r.cut = true;
              clear(pending, ia);
            }
          }
          for (uint64_t m = lin & active[size_t(w)]; m; m &= m - 1) {
            const int ia = w * 64 + __builtin_ctzll(m);
            RpcLeafFloat lf;
            lf.valid = true;
            if (plain) {
              // classify() reduced to what it does here: a transparent sample
              // adds nothing (RpcFloatAccum::add), and the rest take the TF's
              // opacity, corrected alpha and colour (f = 1, no specular).
              const float v = pl[size_t(k) * ks + size_t(ia)];
              if (v < sh.zero_below) continue;
              const HybridShaderFloat::Sample cs = sh.sample(v);
              if (cs.opacity <= 0) continue;
              lf.value = v;
              lf.alpha = cs.alpha;
              sh.colour(cs, 1.0, 0.0, lf.c);
            } else {
              classify(rays[size_t(ia)], ia, k, lf, true);
            }
            RpcFloatAccum& acc = accs[size_t(ia)];
            acc.add(lf);
            if (acc.stop) {
              clear(active, ia);
              if (acc.ert_stop) set(pending, ia);
            }
          }
        }
      };
      // The incoming plane (scanline b + border; with the one-plane ring, b
      // itself) in chunks of slices, and the rows of this scanline whose
      // neighbours in it (k+S; Gouraud's next slice sample k+2S) are ready, so
      // both stay in cache.
      constexpr int kChunk = 16;
      const int ahead = (gouraud ? 2 : 1) * S;
      int k_next = 0;
      for (int t0 = 0; t0 < nm; t0 += kChunk) {
        const int t1 = std::min(nm, t0 + kChunk);
        plane(y + Bp, abc.incoming(), t0, t1);
        for (const int k_end = t1 == nm ? K : std::max(0, trilin_rows_ready(g, t1) - ahead); k_next < k_end; ++k_next)
          row(k_next);
      }
      st.samples += taken;
      st.skipped += in_range - taken;
      for (int a = g.a_min; a <= g.a_max; ++a) {
        const RayState& r = rays[size_t(a - g.a_min + Bd)];
        const RpcFloatPixel px = accs[size_t(a - g.a_min + Bd)].finish(r.cut);
        st.ert += px.terminated;
        float* o = base.px(a - g.a_min, y);
        for (int q = 0; q < 4; ++q) o[q] = px.rgba[q];
      }
      abc.advance();
    }
  }
};

}  // namespace

HybridResult render_hybrid(const Volume& vol, const HybridParams& p, VolumeAccel* cache, HybridClassified* classified) {
  p.validate();
  const auto start = std::chrono::steady_clock::now();
  const Frame fr(vol, p);
  const HybridGeometry& g = fr.g;
  HybridResult res;
  res.geometry = g;
  if (p.count_voxel_fetches) res.voxel_fetches.assign(vol.voxel_count(), 0);
  uint8_t* counter = p.count_voxel_fetches ? res.voxel_fetches.data() : nullptr;
  const int threads = resolve_threads(p.render.threads);
  const int H = g.height(), Wd = g.width();
  // Bands of scanlines, one per task; each band primes its ABC buffers with the
  // scanlines above it, or without gradients holds the beams of the one above
  // it (see prp.h for why the counts stay thread-independent).
  // Eight bands per thread: with leaping a band's cost follows how much of the
  // object it crosses (9 to 57 ms on bonsai at 512^2), and four per thread left
  // a thread idle for the last band; the extra priming planes cost under 2 %.
  const int bands = std::max(1, std::min(H / 8, threads * 8));
  const int band_h = (H + bands - 1) / bands;
  std::vector<Band> per(static_cast<size_t>(threads));
  std::vector<long long> beams(static_cast<size_t>(threads), 0), voxels(static_cast<size_t>(threads), 0);
  auto run = [&](auto& path, auto& base) {
    parallel_tiles(
        1, H, band_h, threads,
        [&](int t, int, int y0, int, int y1) {
          BeamBuffer buf(vol, g, counter);
          buf.set_lazy(!p.render.bit_accurate && !g.perspective);  // the float path's TrilinSlice fills what it reads
          path.band(y0, y1, buf, base, per[size_t(t)]);
          beams[size_t(t)] += buf.beams_fetched;
          voxels[size_t(t)] += buf.voxels_fetched;
        },
        p.render.progress);
  };
  if (p.render.bit_accurate) {
    const FixedPath path(fr);
    res.base_fixed.width = Wd;
    res.base_fixed.height = H;
    res.base_fixed.rgba.assign(size_t(Wd) * H * 4, 0);
    run(path, res.base_fixed);
  } else {
    HybridShaderFloat sh(vol, p, g, fr.cam);
    // Unset: a FloatPath band writes every pixel of its rows, and the two classified paths'
    // bands zero their rows first, each in its own thread (zeroing the whole plane here ran
    // serially, before the bands started).
    res.base = Image(Wd, H, Image::Unset{});
    RenderStats rs;  // of the two run-length paths (classified.h)
    const Projection pr = p.render.projection;
    const bool runs = !p.preclassified && classified && p.render.space_leaping && pr == Projection::kComposite &&
                      !g.perspective && g.S == 1 && g.B == 1 && !sh.uses_gradient && hybrid_runs_threshold(sh) > 0;
    bool ran = false;  // one of the run-length paths drew the base plane
    if (p.preclassified) {
      if (!sh.grad_opacity_unit)
        throw param_error("pre-classified hybrid: not defined for a gradient-opacity TF (it classifies by value)");
      HybridClassified local;
      HybridClassified& cls = classified ? *classified : local;
      cls.prepare(vol, sh, p.render.shading);
      const double before = cls.build_seconds;
      render_hybrid_classified(cls, g, sh, p.render, threads, res.base, rs);
      res.stats.classify_seconds = cls.build_seconds - before;
      res.stats.classified_voxels = cls.voxels(g.major());
      ran = true;
    } else if (runs) {
      // No sample reads a gradient: leaping over the footprints of value runs,
      // kept by the caller (classified.h); the same image as FloatPath's. Runs
      // over the memory limit fall back to FloatPath.
      classified->prepare_values(vol, hybrid_runs_threshold(sh));
      ran = render_hybrid_runs(*classified, g, sh, p.render, threads, res.base, rs);
    }
    if (!ran) {
      // Leaping (leap.h) never changes the image; where its argument does not hold it is off.
      std::optional<HybridLeap> leap;
      if (p.render.space_leaping && !g.perspective && !(p.shading_model == HybridShading::kGouraud && g.S > 1) &&
          (pr == Projection::kComposite || pr == Projection::kFirstOpaque || pr == Projection::kLastOpaque)) {
        VolumeAccel local;
        VolumeAccel* accel = cache ? cache : &local;
        if (!accel->matches(vol)) {
          if (cache)
            cache->build(vol, threads);
          else
            block_min_max(vol, threads, local.block_lo, local.block_hi);
        }
        leap.emplace(vol, g, accel->block_lo, accel->block_hi, OpacityRanges(sh.opacity, HybridShaderFloat::kTable),
                     sh.uses_gradient || g.S > 1, threads);
      }
      const FloatPath path(fr, std::move(sh), leap ? &*leap : nullptr);
      run(path, res.base);
    } else {
      per[0].rays = rs.rays, per[0].samples = rs.samples, per[0].skipped = rs.skipped, per[0].ert = rs.early_terminated;
    }
  }
  const auto warp_start = std::chrono::steady_clock::now();
  const ViewParams& v = p.render.view;
  if (p.render.bit_accurate) {
    res.image_fixed = g.perspective ? warp_fixed_projective(res.base_fixed, g.warp_h, v.width, v.height,
                                                            p.fixed.warp_frac_bits, p.fixed.warp_weight_bits, threads)
                                    : warp_fixed(res.base_fixed, g.warp, v.width, v.height, p.fixed.warp_frac_bits,
                                                 p.fixed.warp_weight_bits, threads);
    res.base = hybrid_fixed_to_image(res.base_fixed, p.render.projection, p.fixed);
    res.image = hybrid_fixed_to_image(res.image_fixed, p.render.projection, p.fixed);
  } else {
    res.image = g.perspective ? warp_float_projective(res.base, g.warp_h, v.width, v.height, threads)
                              : warp_float(res.base, g.warp, v.width, v.height, threads);
  }
  const auto end = std::chrono::steady_clock::now();
  HybridStats& st = res.stats;
  for (size_t t = 0; t < per.size(); ++t) {
    st.render.rays += per[t].rays;
    st.render.samples += per[t].samples;
    st.render.skipped += per[t].skipped;
    st.render.early_terminated += per[t].ert;
    st.trilin_samples += per[t].trilin;
    st.beams_fetched += beams[t];
    st.voxels_fetched += voxels[t];
  }
  st.render.seconds = std::chrono::duration<double>(end - start).count();
  st.warp_seconds = std::chrono::duration<double>(end - warp_start).count();
  st.major_axis = g.major();
  st.traversal_axes = g.vol_axis;
  st.traversal_flip = g.flip;
  st.du = g.du;
  st.dw = g.dw;
  st.DU = g.DU;
  st.DW = g.DW;
  st.base_width = Wd;
  st.base_height = H;
  st.samples_per_ray = g.K;
  st.rpc_leaves = rpc_leaves_for(g.K);
  st.rpc_levels = rpc_levels_for(g.K);
  st.rpc_vcus = st.rpc_leaves - 1;
  st.rpc_pixels = (long long)Wd * H;
  st.prp_rows = st.beams_fetched;
  st.volume_voxels = (long long)vol.voxel_count();
  if (p.count_voxel_fetches) {
    st.max_fetches_per_voxel = 0;
    st.voxels_never_fetched = 0;
    for (uint8_t c : res.voxel_fetches) {
      st.max_fetches_per_voxel = std::max<int>(st.max_fetches_per_voxel, c);
      st.voxels_never_fetched += c == 0;
    }
  }
  return res;
}

}  // namespace vrw

namespace vrw {
RenderParams hybrid_equivalent_image_order(const Volume& vol, const HybridParams& p) {
  RenderParams r = p.render;
  const Camera cam(vol, r.view);
  const HybridGeometry g = make_hybrid_geometry(vol, cam, p.ray_oversample, p.slice_samples, p.fixed.pos_frac_bits);
  const double ref = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  r.step = g.sample_length / ref;
  r.bit_accurate = false;
  r.gradient = GradientMode::kCentral4;
  const Vec3 lp = r.lights.empty() ? Vec3{-1, -1, -2} : r.lights[0].position;
  r.lights = {Light{normalize(lp) * 1e4, r.lights.empty() ? 1.0 : r.lights[0].intensity}};
  return r;
}
}  // namespace vrw
