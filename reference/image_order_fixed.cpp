#include "reference/image_order_fixed.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "reference/parallel.h"

namespace vrw {

uint64_t isqrt64(uint64_t x) {
  uint64_t r = uint64_t(std::sqrt(double(x)));
  while (r > 0 && r * r > x) --r;
  while ((r + 1) * (r + 1) <= x) ++r;
  return r;
}

int64_t round_fixed(double v, int bits) { return std::llround(v * double(int64_t(1) << bits)); }

void fill_color_luts(const TransferFunction& tf, int lut_value_bits, int color_bits, int ks_bits,
                     std::vector<uint16_t>& rgb, std::vector<uint16_t>& ks) {
  const int nv = 1 << lut_value_bits;
  rgb.resize(size_t(nv) * 3);
  ks.resize(size_t(nv));
  for (int vi = 0; vi < nv; ++vi) {
    const double x = (vi + 0.5) / nv;
    for (int c = 0; c < 3; ++c) rgb[size_t(vi) * 3 + c] = uint16_t(round_fixed(tf.color[size_t(c)](x), color_bits));
    ks[size_t(vi)] = uint16_t(round_fixed(tf.specular(x), ks_bits));
  }
}

std::vector<uint32_t> specular_power_table(double power, int normal_bits) {
  std::vector<uint32_t> t(1024);
  for (int i = 0; i < 1024; ++i) t[size_t(i)] = uint32_t(round_fixed(std::pow(i / 1023.0, power), normal_bits));
  return t;
}

int64_t gradient_index_scale(double gradient_max, int voxel_bits, int grad_bits, int lut_grad_bits) {
  const int gshift = voxel_bits + 2 - grad_bits;
  const double m_max = gradient_max * double((1 << voxel_bits) - 1) * 2.0 / double(1 << gshift);
  return std::llround(double(int64_t(1) << 24) * (1 << lut_grad_bits) / m_max);
}

FixedFrame::FixedFrame(const Volume& vol, const RenderParams& p, const FrameSetup& frame)
    : cfg(p.fixed), gradient(p.gradient), projection(p.projection), shading(p.shading) {
  cfg.validate();
  const int V = cfg.voxel_bits, vb = cfg.lut_value_bits, gb = cfg.lut_grad_bits, NB = cfg.normal_bits;
  const int nv = 1 << vb, ng = 1 << gb;
  const double r = frame.step_world / frame.ref_length;
  // LUT entries hold the TF at the centre of each index bin; opacity is
  // corrected for the step length here, once per frame, as a host would.
  alpha.resize(size_t(nv) * ng);
  opaque.resize(alpha.size());
  for (int vi = 0; vi < nv; ++vi) {
    const double x = (vi + 0.5) / nv;
    const double op = p.tf.opacity(x);
    for (int gi = 0; gi < ng; ++gi) {
      const double a_raw = op * p.tf.gradient_opacity((gi + 0.5) / ng);
      const double a = 1.0 - std::pow(1.0 - std::min(1.0, a_raw), r);
      alpha[size_t(vi) * ng + gi] =
          uint16_t(std::min<int64_t>(int64_t(1) << cfg.alpha_bits, round_fixed(a, cfg.alpha_bits)));
      opaque[size_t(vi) * ng + gi] = a_raw >= p.opaque_threshold && a_raw > 0;
    }
  }
  fill_color_luts(p.tf, vb, cfg.color_bits, cfg.ks_bits, rgb, ks);
  spec_pow = specular_power_table(p.specular_power, NB);
  grad_index_scale = gradient_index_scale(p.tf.gradient_max, V, cfg.grad_bits, gb);
  const double smax = std::max({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  for (int a = 0; a < 3; ++a) {
    axis_scale[a] = round_fixed(frame.ref_length / vol.spacing[size_t(a)], 14);
    world_scale[a] = round_fixed(vol.spacing[size_t(a)] / smax, 14);
  }
  ka = round_fixed(p.ambient, NB);
  kd = round_fixed(p.diffuse, NB);
  num_lights = int(p.lights.size());
  for (int l = 0; l < num_lights; ++l) {
    for (int a = 0; a < 3; ++a)
      light_pos[l][a] = round_fixed(frame.light_world[size_t(l)][a] / vol.spacing[size_t(a)], cfg.pos_frac_bits);
    light_intensity[l] = round_fixed(p.lights[size_t(l)].intensity, NB);
  }
  perspective = frame.camera.perspective();
  for (int a = 0; a < 3; ++a) {
    view_vec[a] = round_fixed(-frame.camera.forward()[a], NB);
    eye_pos[a] = round_fixed(frame.camera.eye()[a] / vol.spacing[size_t(a)], cfg.pos_frac_bits);
  }
  depth_cue = p.depth_cue > 0;
  ert = round_fixed(p.ert_threshold, cfg.accum_bits);
  xray_scale = uint64_t(std::llround(std::ldexp(p.xray_gain * frame.step_world / frame.camera.diagonal() *
                                                    double(int64_t(1) << cfg.accum_bits) / double((1 << V) - 1),
                                                32)));
}

FixedRay make_fixed_ray(const FixedFrame& ff, const FrameSetup& frame, const RaySegment& seg) {
  FixedRay r;
  r.count = seg.count;
  for (int a = 0; a < 3; ++a) {
    r.p0[a] = round_fixed(seg.p0[a], ff.cfg.pos_frac_bits);
    r.dp[a] = round_fixed(seg.dp[a], ff.cfg.pos_frac_bits);
  }
  if (ff.depth_cue) {
    // cue(t) = 1 - depth_cue * (t - front) / (back - front), linear in the sample index.
    const double range = frame.cue_t_back - frame.cue_t_front;
    r.cue0 = round_fixed(1.0 - frame.depth_cue * (seg.t0 - frame.cue_t_front) / range, 24);
    r.dcue = round_fixed(-frame.depth_cue * seg.dt / range, 24);
  }
  return r;
}

namespace {

struct Datapath {
  const FixedFrame& ff;
  const Volume& vol;
  const int F, W, V, NB, AB;
  const int64_t one_n, one_a;
  const int vshift, gshift;
  const int64_t gmin, gmax;

  Datapath(const FixedFrame& f, const Volume& v)
      : ff(f),
        vol(v),
        F(f.cfg.pos_frac_bits),
        W(f.cfg.weight_bits),
        V(f.cfg.voxel_bits),
        NB(f.cfg.normal_bits),
        AB(f.cfg.accum_bits),
        one_n(int64_t(1) << NB),
        one_a(int64_t(1) << AB),
        vshift(16 - V),
        gshift(V + 2 - f.cfg.grad_bits),
        gmin(-(int64_t(1) << (f.cfg.grad_bits - 1))),
        gmax((int64_t(1) << (f.cfg.grad_bits - 1)) - 1) {}

  int64_t voxel(int i, int j, int k) const { return int64_t(vol.at_or_zero(i, j, k) >> vshift); }
  int64_t lerp(int64_t a, int64_t b, int64_t w) const { return a + (((b - a) * w + (int64_t(1) << (W - 1))) >> W); }
  int64_t trilerp(const int64_t c[8], const int64_t w[3]) const {
    const int64_t a = lerp(c[0], c[1], w[0]), b = lerp(c[2], c[3], w[0]), cc = lerp(c[4], c[5], w[0]),
                  d = lerp(c[6], c[7], w[0]);
    return lerp(lerp(a, b, w[1]), lerp(cc, d, w[1]), w[2]);
  }

  // Stage 5: gradient components, 2x-derivative units before the width shift.
  void gradient(const int base[3], const int64_t v[8], const int64_t w[3], int64_t g[3]) const {
    if (ff.gradient == GradientMode::kFast) {
      auto bilerp = [&](int64_t a, int64_t b, int64_t c, int64_t d, int64_t wu, int64_t wv) {
        return lerp(lerp(a, b, wu), lerp(c, d, wu), wv);
      };
      g[0] = bilerp(2 * (v[1] - v[0]), 2 * (v[3] - v[2]), 2 * (v[5] - v[4]), 2 * (v[7] - v[6]), w[1], w[2]);
      g[1] = bilerp(2 * (v[2] - v[0]), 2 * (v[3] - v[1]), 2 * (v[6] - v[4]), 2 * (v[7] - v[5]), w[0], w[2]);
      g[2] = bilerp(2 * (v[4] - v[0]), 2 * (v[5] - v[1]), 2 * (v[6] - v[2]), 2 * (v[7] - v[3]), w[0], w[1]);
    } else {
      int64_t c[3][8];
      for (int n = 0; n < 8; ++n) {
        const int i = base[0] + (n & 1), j = base[1] + ((n >> 1) & 1), k = base[2] + (n >> 2);
        if (ff.gradient == GradientMode::kCentral4) {
          c[0][n] = voxel(i + 1, j, k) - voxel(i - 1, j, k);
          c[1][n] = voxel(i, j + 1, k) - voxel(i, j - 1, k);
          c[2][n] = voxel(i, j, k + 1) - voxel(i, j, k - 1);
        } else {
          for (int axis = 0; axis < 3; ++axis) {
            auto V_ = [&](int a, int u, int t) {
              return axis == 0   ? voxel(i + a, j + u, k + t)
                     : axis == 1 ? voxel(i + u, j + a, k + t)
                                 : voxel(i + u, j + t, k + a);
            };
            auto side = [&](int a) {
              return 2 * V_(a, 0, 0) + V_(a, -1, 0) + V_(a, 1, 0) + V_(a, 0, -1) + V_(a, 0, 1);
            };
            c[axis][n] = side(1) - side(-1);
          }
        }
      }
      for (int a = 0; a < 3; ++a) {
        g[a] = trilerp(c[a], w);
        if (ff.gradient == GradientMode::kStencil7) g[a] = (g[a] * 10923 + 32768) >> 16;
      }
    }
    for (int a = 0; a < 3; ++a) {
      g[a] = std::min(gmax, std::max(gmin, g[a] >> gshift));
      g[a] = (g[a] * ff.axis_scale[a] + 8192) >> 14;
    }
  }

  // Unit vector of an index-space vector d (pos_frac_bits), in normal_bits.
  bool unit_from_index(const int64_t d[3], int64_t out[3]) const {
    int64_t w[3];
    for (int a = 0; a < 3; ++a) w[a] = (d[a] * ff.world_scale[a]) >> 14;
    const uint64_t len = isqrt64(uint64_t(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]));
    if (len == 0) return false;
    for (int a = 0; a < 3; ++a) out[a] = (w[a] * one_n) / int64_t(len);
    return true;
  }
  int64_t clamp_dot(const int64_t a[3], const int64_t b[3]) const {
    const int64_t d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) >> NB;
    return std::min(one_n, std::max<int64_t>(0, d));
  }

  // Stage 8: COLOSSUS. Returns the shaded colour in accum_bits.
  void shade(const int64_t g[3], uint64_t mag, const int64_t P[3], int vi, int64_t cue, int64_t c[3]) const {
    const uint16_t* base = &ff.rgb[size_t(vi) * 3];
    if (!ff.shading) {
      for (int q = 0; q < 3; ++q) c[q] = int64_t(base[q]) << (AB - ff.cfg.color_bits);
    } else {
      int64_t diff = 0, spec = 0;
      if (mag == 0) {
        diff = one_n;  // no gradient: fully lit, no highlight (as the float path)
      } else {
        int64_t n[3], v[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a) n[a] = -(g[a] * one_n) / int64_t(mag);
        bool have_v = true;
        if (ff.perspective) {
          const int64_t d[3] = {ff.eye_pos[0] - P[0], ff.eye_pos[1] - P[1], ff.eye_pos[2] - P[2]};
          have_v = unit_from_index(d, v);
        } else {
          for (int a = 0; a < 3; ++a) v[a] = ff.view_vec[a];
        }
        if (have_v && n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0)
          for (auto& x : n) x = -x;
        for (int l = 0; l < ff.num_lights; ++l) {
          const int64_t d[3] = {ff.light_pos[l][0] - P[0], ff.light_pos[l][1] - P[1], ff.light_pos[l][2] - P[2]};
          int64_t L[3];
          if (!unit_from_index(d, L)) continue;
          diff += (ff.light_intensity[l] * clamp_dot(n, L)) >> NB;
          int64_t h[3] = {L[0] + v[0], L[1] + v[1], L[2] + v[2]};
          const uint64_t hl = isqrt64(uint64_t(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]));
          if (hl == 0) continue;
          for (auto& x : h) x = (x * one_n) / int64_t(hl);
          const int64_t ndh = clamp_dot(n, h);
          const int64_t sp = ff.spec_pow[size_t((ndh * 1023 + (one_n >> 1)) >> NB)];
          spec += (ff.light_intensity[l] * sp) >> NB;
        }
      }
      const int64_t f = ff.ka + ((ff.kd * diff) >> NB);
      const int64_t ks = int64_t(ff.ks[size_t(vi)]) << (AB - ff.cfg.ks_bits);
      for (int q = 0; q < 3; ++q) {
        const int64_t col = int64_t(base[q]) << (AB - ff.cfg.color_bits);
        c[q] = std::min(one_a, ((col * f) >> NB) + ((ks * spec) >> NB));
      }
    }
    if (ff.depth_cue)
      for (int q = 0; q < 3; ++q) c[q] = (c[q] * cue) >> NB;
  }

  FixedPixel ray(const FixedRay& r, RenderStats& st) const {
    FixedPixel px;
    if (r.count == 0) return px;
    ++st.rays;
    const int gb = ff.cfg.lut_grad_bits, ng = 1 << gb;
    const bool composite = ff.projection == Projection::kComposite;
    int64_t C[3] = {0, 0, 0}, A = 0, smax = 0;
    uint64_t xsum = 0;
    bool found = false;
    const int64_t wmask = (int64_t(1) << F) - 1;
    for (int k = 0; k < r.count; ++k) {
      ++st.samples;
      // 1-2: ASQ position, cell and weights.
      int64_t P[3], w[3];
      int base[3];
      for (int a = 0; a < 3; ++a) {
        P[a] = r.p0[a] + int64_t(k) * r.dp[a];
        base[a] = int(P[a] >> F);
        w[a] = (P[a] & wmask) >> (F - W);
      }
      // 3-4: VoluMem fetch and REX interpolation.
      int64_t v[8];
      for (int n = 0; n < 8; ++n) v[n] = voxel(base[0] + (n & 1), base[1] + ((n >> 1) & 1), base[2] + (n >> 2));
      const int64_t S = trilerp(v, w);
      if (ff.projection == Projection::kMip) {
        smax = std::max(smax, S);
        found = true;
        continue;
      }
      if (ff.projection == Projection::kWeightedSum) {
        xsum += uint64_t(S);
        continue;
      }
      // 5-6: gradient and magnitude.
      int64_t g[3];
      gradient(base, v, w, g);
      const uint64_t mag = isqrt64(uint64_t(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
      // 7: LUTs.
      const int vi = int(S >> (V - ff.cfg.lut_value_bits));
      const int gi = int(std::min<uint64_t>(uint64_t(ng - 1), (mag * uint64_t(ff.grad_index_scale)) >> 24));
      const size_t li = size_t(vi) * ng + size_t(gi);
      const int64_t alpha = ff.alpha[li];
      if (composite ? alpha == 0 : !ff.opaque[li]) continue;
      const int64_t cue =
          ff.depth_cue ? std::min(one_n, std::max<int64_t>(0, (r.cue0 + int64_t(k) * r.dcue) >> (24 - NB))) : one_n;
      // 8: COLOSSUS.
      int64_t c[3];
      shade(g, mag, P, vi, cue, c);
      if (!composite) {
        for (int q = 0; q < 3; ++q) C[q] = c[q];
        A = one_a;
        found = true;
        if (ff.projection == Projection::kFirstOpaque) break;
        continue;
      }
      // 9: COMET.
      const int64_t a = alpha << (AB - ff.cfg.alpha_bits);
      const int64_t wgt = ((one_a - A) * a + (one_a >> 1)) >> AB;
      for (int q = 0; q < 3; ++q) C[q] += (wgt * c[q] + (one_a >> 1)) >> AB;
      A += wgt;
      if (A >= ff.ert) {
        ++st.early_terminated;
        break;
      }
    }
    if (ff.projection == Projection::kMip) {
      if (found) px.rgba[0] = px.rgba[1] = px.rgba[2] = smax, px.rgba[3] = one_a;
    } else if (ff.projection == Projection::kWeightedSum) {
      const int64_t x = int64_t(std::min<uint64_t>(uint64_t(one_a), (xsum * ff.xray_scale) >> 32));
      px.rgba[0] = px.rgba[1] = px.rgba[2] = x;
      px.rgba[3] = one_a;
    } else {
      for (int q = 0; q < 3; ++q) px.rgba[q] = C[q];
      px.rgba[3] = A;
    }
    return px;
  }
};

}  // namespace

FixedPixel fixed_datapath_ray(const FixedFrame& ff, const Volume& vol, const FixedRay& ray, RenderStats& st) {
  return Datapath(ff, vol).ray(ray, st);
}

void fixed_to_float(const FixedFrame& ff, const FixedPixel& px, float out[4]) {
  const double one_a = double(int64_t(1) << ff.cfg.accum_bits);
  const double scale = ff.projection == Projection::kMip ? 1.0 / double((1 << ff.cfg.voxel_bits) - 1) : 1.0 / one_a;
  for (int q = 0; q < 3; ++q) out[q] = float(double(px.rgba[q]) * scale);
  out[3] = float(double(px.rgba[3]) / one_a);
}

Image render_image_order_fixed(const Volume& vol, const RenderParams& p, RenderStats* stats) {
  p.validate();
  const auto start = std::chrono::steady_clock::now();
  const FrameSetup frame(vol, p);
  const FixedFrame ff(vol, p, frame);
  const Datapath dp(ff, vol);
  Image img(p.view.width, p.view.height);
  const int threads = resolve_threads(p.threads);
  std::vector<RenderStats> per(static_cast<size_t>(threads));
  parallel_tiles(
      img.width, img.height, 16, threads,
      [&](int t, int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const RaySegment seg = setup_ray(vol, frame.camera.ray(x, y), frame.step_world);
            fixed_to_float(ff, dp.ray(make_fixed_ray(ff, frame, seg), per[size_t(t)]), img.px(x, y));
          }
      },
      p.progress);
  if (stats) {
    *stats = RenderStats{};
    for (const auto& s : per) stats->add(s);
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

Image render_image_order(const Volume& vol, const RenderParams& p, RenderStats* stats, VolumeAccel* cache) {
  return p.bit_accurate ? render_image_order_fixed(vol, p, stats) : render_image_order_float(vol, p, stats, cache);
}

}  // namespace vrw
