// Shared helpers for the VF-Ray tests: small meshes built in code, an
// unshaded RenderParams, and the independent brute-force reference caster.
#pragma once
#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "reference/camera.h"
#include "reference/image.h"
#include "reference/render_params.h"
#include "reference/vfray/mesh.h"
#include "reference/vfray/mesh_io.h"
#include "reference/vfray/vfray.h"
#include "reference/volume.h"

namespace vfray_test {

using namespace vrw;
using namespace vrw::vfray;

inline std::string data(const std::string& f) { return std::string(VRW_DATA_DIR) + "/tetra/" + f; }

inline std::string tmp(const std::string& name) {
  return testing::TempDir() + "vrw_vfray_" + std::to_string(getpid()) + "_" + name;
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// A regular volume of an analytic field f(x, y, z) over the world box
// [0, ext]^3 sampled at n^3 voxels (normalised values, window [0, 1]).
inline Volume field_volume(int n, double ext, const std::function<double(double, double, double)>& f,
                           const std::string& name = "field") {
  const double h = ext / (n - 1);
  Volume v = make_volume({n, n, n}, {h, h, h}, name);
  v.source_type = VoxelType::kFloat32;
  v.window_lo = 0;
  v.window_hi = 1;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double t = std::min(1.0, std::max(0.0, f(i * h, j * h, k * h)));
        v.data[v.index(i, j, k)] = uint16_t(std::lround(t * 65535));
      }
  return v;
}

// Unshaded params as VF-Ray needs them.
inline RenderParams params(int w, int h, double az, double el, const TransferFunction& tf) {
  RenderParams p;
  p.view.width = w;
  p.view.height = h;
  p.view.azimuth = az;
  p.view.elevation = el;
  p.tf = tf;
  p.shading = false;
  p.threads = 2;
  return p;
}

inline TransferFunction tf_linear(double a_hi, bool coloured = true) {
  TransferFunction tf;
  tf.opacity = PiecewiseLinear({{0.0, 0.0}, {1.0, a_hi}}, "test opacity");
  if (coloured)
    tf.color = {PiecewiseLinear({{0.0, 0.1}, {1.0, 1.0}}, "r"), PiecewiseLinear({{0.0, 0.9}, {1.0, 0.2}}, "g"),
                PiecewiseLinear({{0.0, 0.5}, {0.5, 0.9}, {1.0, 0.3}}, "b")};
  return tf;
}

// A copy of `m` keeping only the cells for which keep(cell centroid) holds,
// connectivity rebuilt (makes non-convex meshes from regular ones).
inline TetMesh carve(const TetMesh& m, const std::function<bool(double, double, double)>& keep) {
  TetMesh o;
  o.name = m.name + " carved";
  o.lv = m.lv;
  for (const Cell& c : m.lc) {
    double x = 0, y = 0, z = 0;
    for (int i = 0; i < 4; ++i) {
      const Vertex& p = m.lv[size_t(c.v[size_t(i)])];
      x += p.x / 4;
      y += p.y / 4;
      z += p.z / 4;
    }
    if (keep(x, y, z)) o.lc.push_back({c.v, {-1, -1, -1, -1}});
  }
  MeshOptions mo;
  mo.window_given = true;
  mo.window_lo = m.window_lo;
  mo.window_hi = m.window_hi;
  mo.scalars_normalised = true;
  mo.unit_length = m.unit_length;
  finish_mesh(o, mo);
  return o;
}

// Independent brute-force reference: sample each ray at small even steps
// (midpoint rule), find the cell holding each sample with a uniform-grid
// spatial index, interpolate barycentrically in double, composite with the
// step-corrected opacity of the regular casters. Shares only Camera (the view
// convention) and the TF with VF-Ray.
class BruteForce {
 public:
  explicit BruteForce(const TetMesh& m) : m_(m) {
    const double n = std::cbrt(double(m.lc.size())) * 1.5;
    for (int a = 0; a < 3; ++a) {
      lo_[a] = m.bbox_min[size_t(a)];
      const double e = m.bbox_max[size_t(a)] - lo_[a];
      res_[a] = std::max(1, int(n));
      cell_[a] = e > 0 ? e / res_[a] : 1;
    }
    std::vector<std::vector<int>> grid(size_t(res_[0]) * res_[1] * res_[2]);
    for (size_t c = 0; c < m.lc.size(); ++c) {
      int b0[3], b1[3];
      for (int a = 0; a < 3; ++a) {
        double mn = 1e300, mx = -1e300;
        for (int i = 0; i < 4; ++i) {
          const float* q = &m.lv[size_t(m.lc[c].v[size_t(i)])].x;
          mn = std::min(mn, double(q[a]));
          mx = std::max(mx, double(q[a]));
        }
        b0[a] = clampi(int(std::floor((mn - lo_[a]) / cell_[a] - 1e-9)), a);
        b1[a] = clampi(int(std::floor((mx - lo_[a]) / cell_[a] + 1e-9)), a);
      }
      for (int k = b0[2]; k <= b1[2]; ++k)
        for (int j = b0[1]; j <= b1[1]; ++j)
          for (int i = b0[0]; i <= b1[0]; ++i) grid[(size_t(k) * res_[1] + j) * res_[0] + i].push_back(int(c));
    }
    start_.push_back(0);
    for (const auto& g : grid) {
      for (int c : g) items_.push_back(c);
      start_.push_back(items_.size());
    }
  }

  // Normalised scalar at p, or -1 outside every cell.
  double sample(double x, double y, double z, int& hint) const {
    if (hint >= 0 && inside(hint, x, y, z, nullptr)) return value(hint, x, y, z);
    int g[3];
    const double q[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      const double f = (q[a] - lo_[a]) / cell_[a];
      if (f < -1e-9 || f > res_[a] + 1e-9) return -1;
      g[a] = clampi(int(std::floor(f)), a);
    }
    const size_t b = (size_t(g[2]) * res_[1] + g[1]) * res_[0] + g[0];
    for (size_t i = start_[b]; i < start_[b + 1]; ++i)
      if (inside(items_[i], x, y, z, nullptr)) {
        hint = items_[i];
        return value(hint, x, y, z);
      }
    return -1;
  }

  Image render(const RenderParams& p, double step) const {
    const Volume frame = frame_volume(m_);
    const Camera cam(frame, p.view);
    const Vec3 o{m_.bbox_min[0], m_.bbox_min[1], m_.bbox_min[2]};
    Image img(p.view.width, p.view.height);
    for (int v = 0; v < img.height; ++v)
      for (int u = 0; u < img.width; ++u) {
        const Ray r = cam.ray(u, v);
        // The bounding box along the ray.
        double t0 = 0, t1 = 1e300;
        for (int a = 0; a < 3; ++a) {
          const double org = r.origin[a] + o[a], d = r.direction[a];
          const double lo = m_.bbox_min[size_t(a)], hi = m_.bbox_max[size_t(a)];
          if (std::fabs(d) < 1e-15) {
            if (org < lo || org > hi) t1 = -1;
            continue;
          }
          double a0 = (lo - org) / d, a1 = (hi - org) / d;
          if (a0 > a1) std::swap(a0, a1);
          t0 = std::max(t0, a0);
          t1 = std::min(t1, a1);
        }
        float* out = img.px(u, v);
        if (!(t1 > t0)) continue;
        const int n = std::max(1, int(std::ceil((t1 - t0) / step)));
        const double dt = (t1 - t0) / n;
        double C[3] = {0, 0, 0}, A = 0, vmax = -1, xsum = 0;
        bool hit = false;
        int hint = -1;
        for (int k = 0; k < n; ++k) {
          const double t = t0 + (k + 0.5) * dt;
          const double s = sample(r.origin.x + o.x + t * r.direction.x, r.origin.y + o.y + t * r.direction.y,
                                  r.origin.z + o.z + t * r.direction.z, hint);
          if (s < 0) continue;
          hit = true;
          vmax = std::max(vmax, s);
          xsum += s * dt;
          const double a = std::min(p.tf.opacity(s), 1 - 1e-6);
          const double alpha = 1 - std::pow(1 - a, dt / m_.unit_length);
          const double w = (1 - A) * alpha;
          for (int c = 0; c < 3; ++c) C[c] += w * p.tf.color[size_t(c)](s);
          A += w;
        }
        if (!hit) continue;
        if (p.projection == Projection::kMip) {
          out[0] = out[1] = out[2] = float(vmax);
          out[3] = 1;
        } else if (p.projection == Projection::kWeightedSum) {
          out[0] = out[1] = out[2] = float(std::min(1.0, p.xray_gain * xsum / cam.diagonal()));
          out[3] = 1;
        } else {
          for (int c = 0; c < 3; ++c) out[c] = float(C[c]);
          out[3] = float(A);
        }
      }
    return img;
  }

 private:
  int clampi(int i, int a) const { return std::min(res_[a] - 1, std::max(0, i)); }
  // Barycentric coordinates of p in cell c (double); inside with a tiny tolerance.
  bool inside(int c, double x, double y, double z, double* lam) const {
    const Cell& cl = m_.lc[size_t(c)];
    double P[4][3];
    for (int i = 0; i < 4; ++i) {
      const Vertex& q = m_.lv[size_t(cl.v[size_t(i)])];
      P[i][0] = q.x, P[i][1] = q.y, P[i][2] = q.z;
    }
    auto det = [](const double* a, const double* b, const double* cc, const double* d) {
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]},
                   w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
      return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
             u[2] * (v[0] * w[1] - v[1] * w[0]);
    };
    const double V = det(P[0], P[1], P[2], P[3]);
    if (V == 0) return false;  // a zero-volume cell holds no sample
    const double p[3] = {x, y, z};
    double l[4];
    l[0] = det(p, P[1], P[2], P[3]) / V;
    l[1] = det(P[0], p, P[2], P[3]) / V;
    l[2] = det(P[0], P[1], p, P[3]) / V;
    l[3] = det(P[0], P[1], P[2], p) / V;
    for (double li : l)
      if (li < -1e-12) return false;
    if (lam)
      for (int i = 0; i < 4; ++i) lam[i] = l[i];
    return true;
  }
  double value(int c, double x, double y, double z) const {
    double l[4];
    inside(c, x, y, z, l);
    double s = 0;
    for (int i = 0; i < 4; ++i) s += l[i] * m_.lv[size_t(m_.lc[size_t(c)].v[size_t(i)])].s;
    return s;
  }
  const TetMesh& m_;
  double lo_[3], cell_[3];
  int res_[3];
  std::vector<int> items_;
  std::vector<size_t> start_;
};

}  // namespace vfray_test
