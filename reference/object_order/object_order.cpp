#include "reference/object_order/object_order.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "reference/object_order/heidelberg.h"
#include "reference/object_order/resampler.h"
#include "reference/object_order/sobel.h"
#include "reference/parallel.h"

namespace vrw::oo {

nlohmann::json ObjectOrderStats::to_json() const {
  nlohmann::json j = render.to_json();
  j["resample_locations"] = locations;
  j["shaded_samples"] = shaded;
  j["planes"] = planes;
  j["rows_resampled"] = rows_resampled;
  j["slices"] = slices;
  j["locations_per_second"] = render.seconds > 0 ? double(locations) / render.seconds : 0.0;
  return j;
}

namespace {

// The two paths as one interface for the band driver.
struct FloatPipe {
  using D = float;
  using G = float;
  FloatGeometryUnit gu;
  FloatDsp dsp;
  FloatPipe(const Volume& vol, const ObjectOrderParams& p, const SliceGrid& g) : gu(vol, p, g), dsp(p, g) {}
  long long row(int v, D* r) const { return gu.row(v, r); }
  void sobel(const D* a, const D* b, const D* c, int W, int K, G* gx, G* gy) const {
    sobel_float(a, b, c, W, K, gx, gy);
  }
  void plane(const D* rho, const G* gx, const G* gy, float* out, int W, PlaneStats& st) const {
    dsp.plane(rho, gx, gy, out, st);
    (void)W;
  }
};

struct FixedPipe {
  using D = uint16_t;
  using G = int16_t;
  FixedGeometryUnit gu;
  FixedDsp dsp;
  int db, gb;
  FixedPipe(const Volume& vol, const ObjectOrderParams& p, const SliceGrid& g)
      : gu(vol, p, g), dsp(p, g), db(p.fixed.density_bits), gb(p.fixed.grad_bits) {}
  long long row(int v, D* r) const { return gu.row(v, r); }
  void sobel(const D* a, const D* b, const D* c, int W, int K, G* gx, G* gy) const {
    sobel_fixed(a, b, c, W, K, db, gb, gx, gy);
  }
  void plane(const D* rho, const G* gx, const G* gy, float* out, int W, PlaneStats& st) const {
    std::vector<int64_t> px(size_t(W) * 4);
    dsp.plane(rho, gx, gy, px.data(), st);
    dsp.to_float(px.data(), out, W);
  }
};

struct BandStats {
  PlaneStats plane;
  long long touched = 0, rows = 0;
};

// Planes [v0, v1): a ring of three resampled rows slides down the band.
template <class Pipe>
void run_band(const Pipe& pipe, const SliceGrid& g, int v0, int v1, Image* img, float* single, BandStats& bs) {
  using D = typename Pipe::D;
  using G = typename Pipe::G;
  const int W = g.width, K = g.slices;
  std::vector<D> ring[3];
  for (auto& r : ring) r.resize(g.row_size());
  std::vector<G> gx(size_t(W) * K), gy(size_t(W) * K);
  bs.touched += pipe.row(v0 - 1, ring[0].data()) + pipe.row(v0, ring[1].data());
  bs.rows += 2;
  for (int v = v0; v < v1; ++v) {
    D* above = ring[(v - v0) % 3].data();
    D* here = ring[(v - v0 + 1) % 3].data();
    D* below = ring[(v - v0 + 2) % 3].data();
    bs.touched += pipe.row(v + 1, below);
    ++bs.rows;
    pipe.sobel(above, here, below, W, K, gx.data(), gy.data());
    pipe.plane(here, gx.data(), gy.data(), single ? single : img->px(0, v), W, bs.plane);
  }
}

template <class Pipe>
Image render_with(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats) {
  p.validate();
  const auto start = std::chrono::steady_clock::now();
  const SliceGrid g(vol, p);
  const Pipe pipe(vol, p, g);
  Image img(g.width, g.height);
  const int threads = resolve_threads(p.threads);
  std::vector<BandStats> per(static_cast<size_t>(threads));
  // A 1-wide "image" of height H in square tiles of planes_per_task: one tile per band.
  parallel_tiles(
      1, g.height, p.planes_per_task, threads,
      [&](int t, int, int y0, int, int y1) { run_band(pipe, g, y0, y1, &img, nullptr, per[size_t(t)]); }, p.progress);
  if (stats) {
    *stats = ObjectOrderStats{};
    for (const auto& b : per) {
      stats->render.rays += b.plane.rays;
      stats->render.early_terminated += b.plane.early_terminated;
      stats->render.samples += b.touched;
      stats->shaded += b.plane.shaded;
      stats->rows_resampled += b.rows;
    }
    stats->locations = stats->rows_resampled * (long long)(g.row_size());
    stats->planes = g.height;
    stats->slices = g.slices;
    stats->render.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

}  // namespace

Image render_object_order_float(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats) {
  return render_with<FloatPipe>(vol, p, stats);
}

Image render_object_order_fixed(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats) {
  return render_with<FixedPipe>(vol, p, stats);
}

Image render_object_order(const Volume& vol, const ObjectOrderParams& p, ObjectOrderStats* stats) {
  return p.bit_accurate ? render_object_order_fixed(vol, p, stats) : render_object_order_float(vol, p, stats);
}

void render_plane(const Volume& vol, const ObjectOrderParams& p, int v, float* out) {
  p.validate();
  const SliceGrid g(vol, p);
  BandStats bs;
  if (p.bit_accurate) {
    const FixedPipe pipe(vol, p, g);
    run_band(pipe, g, v, v + 1, nullptr, out, bs);
  } else {
    const FloatPipe pipe(vol, p, g);
    run_band(pipe, g, v, v + 1, nullptr, out, bs);
  }
}

}  // namespace vrw::oo
