#include "reference/hybrid/classified.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "reference/error.h"
#include "reference/hybrid/trilin.h"
#include "reference/parallel.h"

namespace vrw {

namespace {
constexpr int kCells = 1 << HybridClassified::kNormalBits;
// The octahedral map's fold of the lower hemisphere onto the corners of the
// square (its own inverse).
void fold(double& px, double& py) {
  auto sign_of = [](double x) { return x < 0 ? -1.0 : 1.0; };
  const double qx = (1 - std::fabs(py)) * sign_of(px), qy = (1 - std::fabs(px)) * sign_of(py);
  px = qx, py = qy;
}
}  // namespace

uint32_t HybridClassified::encode_normal(double x, double y, double z) {
  const double l1 = std::fabs(x) + std::fabs(y) + std::fabs(z);
  double px = x / l1, py = y / l1;
  if (z < 0) fold(px, py);
  auto cell = [](double v) { return uint32_t(std::clamp(int((v + 1) * 0.5 * kCells), 0, kCells - 1)); };
  return cell(py) << kNormalBits | cell(px);
}

std::array<double, 3> HybridClassified::decode_normal(uint32_t code) {
  double px = ((code & (kCells - 1)) + 0.5) / kCells * 2 - 1, py = ((code >> kNormalBits) + 0.5) / kCells * 2 - 1;
  const double z = 1 - std::fabs(px) - std::fabs(py);
  if (z < 0) fold(px, py);
  const double l = std::sqrt(px * px + py * py + z * z);
  return {px / l, py / l, z / l};
}

bool HybridClassified::matches(const Volume& vol, const HybridShaderFloat& sh, bool shaded) const {
  return volume_ == &vol && voxel_count_ == vol.voxel_count() && data_ == vol.data.data() && !values_ &&
         shaded_ == shaded && opacity_ == sh.opacity && r_ == sh.r && g_ == sh.g && b_ == sh.b && ks_ == sh.ks;
}

void HybridClassified::prepare(const Volume& vol, const HybridShaderFloat& sh, bool shaded) {
  if (matches(vol, sh, shaded)) return;
  volume_ = &vol, voxel_count_ = vol.voxel_count(), data_ = vol.data.data(), shaded_ = shaded, values_ = false;
  opacity_ = sh.opacity, r_ = sh.r, g_ = sh.g, b_ = sh.b, ks_ = sh.ks;
  // The TF as the float shader reads it: its kept tables, read as it reads them.
  auto tab = [](const std::vector<float>& t, float x) {
    return HybridShaderFloat::lookup(t, HybridShaderFloat::kTable, x);
  };
  colour_.resize(65536);
  specular_.resize(shaded ? 65536 : 0);
  for (int i = 0; i < 65536; ++i) {
    const float v = float(i) * (1.0f / 65535.0f), a = tab(opacity_, v);
    const float rgb[3] = {tab(r_, v), tab(g_, v), tab(b_, v)};
    if (shaded) {
      colour_[size_t(i)] = F4{rgb[0], rgb[1], rgb[2], a};
      specular_[size_t(i)] = tab(ks_, v);
    } else {  // the float shader's colour at f = 1, no specular: min(1, rgb)
      colour_[size_t(i)] = F4{std::min(1.0f, rgb[0]) * a, std::min(1.0f, rgb[1]) * a, std::min(1.0f, rgb[2]) * a, a};
    }
  }
  factor_.clear();  // for the new colours
  for (Axis& a : axes_) a = Axis{};
}

void HybridClassified::prepare_values(const Volume& vol, uint16_t threshold) {
  if (volume_ == &vol && voxel_count_ == vol.voxel_count() && data_ == vol.data.data() && values_ &&
      threshold_ == threshold)
    return;
  volume_ = &vol, voxel_count_ = vol.voxel_count(), data_ = vol.data.data(), shaded_ = false, values_ = true;
  threshold_ = threshold;
  for (Axis& a : axes_) a = Axis{};
}

size_t HybridClassified::bytes() const {
  size_t n = 0;
  for (const Axis& a : axes_)
    for (const Slice& s : a.slices)
      n += s.row_runs.size() * 4 + s.run_voxel.size() * 4 + s.runs.size() * sizeof(Run) + s.value.size() * 2 +
           s.normal.size() * 4;
  return n;
}

long long HybridClassified::voxels(int m) const {
  long long n = 0;
  for (const Slice& s : axes_[size_t(m)].slices)
    if (values_)
      for (const Run& r : s.runs) n += r.end - r.begin;
    else
      n += (long long)s.value.size();
  return n;
}

void HybridClassified::correct(double e) {
  if (!factor_.empty() && corrected_e_ == e) return;
  std::vector<float> ratio(kCorrection + 2);
  for (int i = 0; i <= kCorrection; ++i) {
    const double a = double(i) / kCorrection;
    ratio[size_t(i)] = float(e == 1.0 ? 1.0 : i == 0 ? e : HybridShaderFloat::step_alpha(a, e) / a);
  }
  ratio[kCorrection + 1] = ratio[kCorrection];
  factor_.resize(65536);
  corrected_.resize(shaded_ ? 0 : 65536);
  for (size_t v = 0; v < 65536; ++v) {
    const float ax = std::min(colour_[v][3], 1.0f) * float(kCorrection);
    const int ai = int(ax);
    factor_[v] = ratio[size_t(ai)] + (ratio[size_t(ai) + 1] - ratio[size_t(ai)]) * (ax - float(ai));
    if (!shaded_) corrected_[v] = colour_[v] * factor_[v];
  }
  corrected_e_ = e;
}

const HybridClassified::Axis& HybridClassified::axis(int m, int threads) {
  const Axis* a = try_axis(m, threads);
  if (a) return *a;
  if (volume_->dims[size_t(m == 0 ? 1 : 0)] > 65535)
    throw param_error(std::string(values_ ? "hybrid value runs" : "pre-classified hybrid") +
                      ": volume axes are limited to 65535 voxels");
  if (values_)
    throw param_error("hybrid value runs: they need more than the " + std::to_string(max_bytes >> 20) + " MiB limit");
  throw param_error("pre-classified hybrid: the voxels of non-zero opacity need more than the " +
                    std::to_string(max_bytes >> 20) + " MiB limit (use the post-classified path)");
}

const HybridClassified::Axis* HybridClassified::try_axis(int m, int threads) {
  Axis& ax = axes_[size_t(m)];
  if (ax.built) return &ax;
  if (ax.too_big) return nullptr;
  const auto start = std::chrono::steady_clock::now();
  const Volume& vol = *volume_;
  ax.u = m == 0 ? 1 : 0;
  ax.w = m == 2 ? 1 : 2;
  const int nu = vol.dims[size_t(ax.u)], nw = vol.dims[size_t(ax.w)], nm = vol.dims[size_t(m)];
  const int64_t st[3] = {1, vol.dims[0], int64_t(vol.dims[0]) * vol.dims[1]};
  const int64_t su = st[ax.u], sw = st[ax.w], sm = st[m];
  ax.su = su, ax.sw = sw, ax.sm = sm;
  const uint16_t* d = vol.data.data();
  // A voxel is in a run when its TF opacity is not 0 (or, value runs, when it reaches the threshold).
  auto in_run = [&](uint16_t v) { return values_ ? v >= threshold_ : colour_[v][3] > 0; };
  if (nu > 65535) {  // Run's columns are 16 bits
    ax.too_big = true;
    return nullptr;
  }
  const int dims[3] = {vol.dims[0], vol.dims[1], vol.dims[2]};
  // The axis is counted as it is made: within room, or false.
  std::atomic<size_t> used{0};
  auto build = [&](size_t room) {
    ax.slices.assign(size_t(nm), Slice{});
    used = size_t(nm) * (size_t(nw) + 1) * 4;
    parallel_tiles(1, nm, 4, threads, [&](int, int, int s0, int, int s1) {
      for (int s = s0; s < s1 && used <= room; ++s) {
        Slice& sl = ax.slices[size_t(s)];
        sl.row_runs.assign(size_t(nw) + 1, 0);
        for (int j = 0; j < nw; ++j) {
          sl.row_runs[size_t(j)] = uint32_t(sl.runs.size());
          const uint16_t* row = d + j * sw + s * sm;
          int i = 0;
          while (i < nu) {
            while (i < nu && !in_run(row[i * su])) ++i;
            if (i == nu) break;
            const int i0 = i;
            if (values_) {
              while (i < nu && row[i * su] >= threshold_) ++i;
              sl.runs.push_back(Run{uint16_t(i0), uint16_t(i)});
              continue;
            }
            sl.run_voxel.push_back(uint32_t(sl.value.size()));
            for (; i < nu && in_run(row[i * su]); ++i) {
              sl.value.push_back(row[i * su]);
              if (!shaded_) continue;
              // Central differences, index space, zero outside the volume; then world units.
              int idx[3];
              idx[ax.u] = i, idx[ax.w] = j, idx[m] = s;
              const int64_t at = idx[0] + idx[1] * st[1] + idx[2] * st[2];
              double gr[3];
              for (int q = 0; q < 3; ++q) {
                const double hi = idx[q] + 1 < dims[q] ? d[at + st[q]] : 0.0;
                const double lo = idx[q] > 0 ? d[at - st[q]] : 0.0;
                gr[q] = (hi - lo) * 0.5 / vol.spacing[size_t(q)];
              }
              const double mag = std::sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]);
              sl.normal.push_back(mag > 0 ? encode_normal(-gr[0] / mag, -gr[1] / mag, -gr[2] / mag) : kZeroNormal);
            }
            sl.runs.push_back(Run{uint16_t(i0), uint16_t(i)});
          }
        }
        sl.row_runs[size_t(nw)] = uint32_t(sl.runs.size());
        used += sl.runs.size() * sizeof(Run) + sl.run_voxel.size() * 4 + sl.value.size() * 2 + sl.normal.size() * 4;
      }
    });
    return used <= room;
  };
  // In the room the other axes leave; failing that, they are dropped to make room.
  const size_t others = bytes();
  if (!build(max_bytes - std::min(max_bytes, others))) {
    for (Axis& a : axes_)
      if (&a != &ax) a = Axis{};
    if (others == 0 || !build(max_bytes)) {
      ax = Axis{};
      ax.too_big = true;
      return nullptr;
    }
  }
  ax.built = true;
  build_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return &ax;
}

namespace {

// Rows [y0, y1) of the base plane set to zero. render_hybrid leaves the plane unset, and each
// band of the two paths below zeroes its own rows first, in its own thread.
void zero_rows(Image& base, int y0, int y1) {
  std::fill(base.px(0, y0), base.px(0, y0) + size_t(y1 - y0) * size_t(base.width) * 4, 0.0f);
}

using F4 = HybridClassified::F4;
// A base-image pixel's four floats in place (unaligned, may alias the floats).
typedef float F4u __attribute__((vector_size(16), aligned(4), may_alias));

// A row of one slice decoded per volume column (entry i + 1, so columns -1
// and n_u read the zero guards) into alpha-weighted colours. With the runs it
// wrote: in volume columns (begin, end), and in traversal columns
// (inclusive), ascending.
struct RowBuffer {
  int row = INT32_MIN;
  std::vector<F4> px;
  std::vector<std::pair<int, int>> written, runs;
  void clear() {
    for (const auto& r : written) std::fill(px.begin() + (r.first + 1), px.begin() + (r.second + 1), F4{});
    written.clear();
    runs.clear();
    row = INT32_MIN;
  }
};

// The two decoded rows a base row reads; the next base row's top row is this
// one's bottom, so it is kept.
struct RowPair {
  RowBuffer buf[2];
  explicit RowPair(int nu) {
    for (RowBuffer& b : buf) b.px.assign(size_t(nu) + 2, F4{});
  }
  void clear() {
    for (RowBuffer& b : buf) b.clear();
  }
  // The buffer of row rr; fresh: it is not decoded yet (it was cleared, and
  // the row above, when held, kept).
  RowBuffer& get(int rr, bool& fresh) {
    fresh = false;
    for (RowBuffer& b : buf)
      if (b.row == rr) return b;
    RowBuffer& b = buf[0].row == rr - 1 ? buf[1] : buf[0];
    b.clear();
    b.row = rr;
    fresh = true;
    return b;
  }
};

// A row's runs in traversal columns (first, last), ascending: a decoded
// row's list of them, or its encoded Runs (volume columns, mirrored when the
// traversal flips u).
struct ListedRuns {
  const std::pair<int, int>*lo, *hi;
  bool empty() const { return lo == hi; }
  std::pair<int, int> front() const { return *lo; }
  void pop() { ++lo; }
};
struct EncodedRuns {
  const HybridClassified::Run *lo = nullptr, *hi = nullptr;
  bool flip = false;
  int nu = 0;
  bool empty() const { return lo == hi; }
  std::pair<int, int> front() const {
    if (!flip) return {lo->begin, lo->end - 1};
    return {nu - hi[-1].end, nu - 1 - hi[-1].begin};
  }
  void pop() { flip ? --hi : ++lo; }
};

// The pixels x whose footprint (traversal columns c = x + shift and c + 1)
// meets a run of either row: the union of [first - 1 - shift, last - shift]
// over both rows' runs, ascending.
template <class Runs>
void merge_spans(Runs a, Runs b, int shift, std::vector<std::pair<int, int>>& spans) {
  spans.clear();
  while (!a.empty() || !b.empty()) {
    Runs& from = b.empty() || (!a.empty() && a.front().first <= b.front().first) ? a : b;
    const auto r = from.front();
    from.pop();
    const int lo = r.first - 1 - shift, hi = r.second - shift;
    if (!spans.empty() && lo <= spans.back().second + 1)
      spans.back().second = std::max(spans.back().second, hi);
    else
      spans.emplace_back(lo, hi);
  }
}

// The first pixel >= x of a row that is not opaque (skip links, path halving).
inline int find_open(int* next, int x) {
  while (next[x] != x) x = next[x] = next[next[x]];
  return x;
}

// The rows of an axis's slices along the traversal: a row's runs, and the
// volume index of its voxel at traversal column 0 (columns c of row rr are
// at start + c*step).
struct AxisRows {
  const HybridClassified::Axis& ax;
  int nu, nw;
  bool flip_u, flip_w;
  ptrdiff_t step;
  AxisRows(const HybridClassified::Axis& a, const HybridGeometry& g)
      : ax(a), nu(g.n[0]), nw(g.n[1]), flip_u(g.flip[0]), flip_w(g.flip[1]), step((g.flip[0] ? -1 : 1) * a.su) {}
  int j(int rr) const { return flip_w ? nw - 1 - rr : rr; }
  EncodedRuns runs(const HybridClassified::Slice& sl, int rr) const {
    EncodedRuns r;
    if (rr < 0 || rr >= nw) return r;
    const HybridClassified::Run* all = sl.runs.data();
    r.lo = all + sl.row_runs[size_t(j(rr))], r.hi = all + sl.row_runs[size_t(j(rr)) + 1];
    r.flip = flip_u, r.nu = nu;
    return r;
  }
  ptrdiff_t start(int s, int rr) const { return s * ax.sm + j(rr) * ax.sw + (flip_u ? nu - 1 : 0) * ax.su; }
  // Fetches ahead the voxels of pixels lo .. hi in row rr (the next base
  // row's bottom row) of d, when rows run along the volume's x axis: the
  // samples read a row a few voxels at a time, too sparsely for the
  // hardware to fetch it ahead, and the rows come from memory.
  void prefetch(const uint16_t* d, int s, int rr, ptrdiff_t col, int lo, int hi) const {
    if (ax.su != 1 || rr < 0 || rr >= nw || lo > hi) return;
    const ptrdiff_t at = start(s, rr) + col;
    for (int x = lo; x < hi; x += 32) __builtin_prefetch(d + (at + x * step));
    __builtin_prefetch(d + (at + hi * step));
  }
};

// A row of (alpha*c, alpha) entries: decoded, or (unshaded) the volume's
// voxels through the classification table, where a transparent voxel's entry
// is (0, 0, 0, 0), as a decoded row's zero guards and cleared entries.
struct DecodedRow {
  const F4* px;
  F4 operator[](ptrdiff_t i) const { return px[i]; }
};
struct TabledRow {
  const uint16_t* d;
  ptrdiff_t at;
  const F4* colour;
  F4 operator[](ptrdiff_t i) const { return colour[d[at + i]]; }
};

// One base row's pixels against two rows (top, bottom): pixel x reads entries
// i = off + step*x and i + ustep of each. A plain function of values, so
// nothing in the loop is reloaded after the in-place stores.
template <class Row>
struct RowPass {
  Row top, bot;
  ptrdiff_t off, step, ustep;
  float fu, fw, ert;
  F4u* acc;
  uint8_t* hit;
  int* next;
  // Pixels x0 .. x1 not yet opaque; returns how many were sampled, adds the stopped ones.
  long long run(int x0, int x1, int& stopped) const {
    long long n = 0;
    for (int x = find_open(next, x0); x <= x1; x = find_open(next, x + 1)) {
      ++n;
      hit[x] = 1;
      const ptrdiff_t i = off + step * x, i1 = i + ustep;
      const F4 t0 = top[i], b0 = bot[i];
      const F4 a0 = t0 + (top[i1] - t0) * fu, a1 = b0 + (bot[i1] - b0) * fu;
      const F4 smp = a0 + (a1 - a0) * fw;
      if (smp[3] <= 0) continue;
      F4 o = acc[x];
      o += smp * (1.0f - o[3]);
      acc[x] = o;
      if (o[3] >= ert) {
        next[x] = x + 1;
        ++stopped;
      }
    }
    return n;
  }
};

// The post-classified path's samples of one base row (render_hybrid_runs):
// pixel x reads the voxels at indices t + x*step and one ustep further in
// the top (t) and bottom (b) rows of d. A plain function of values, as
// RowPass.
enum : uint8_t { kActive, kPending, kDone };  // kPending: stopped by ERT, is anything cut?
struct ValuePass {
  const uint16_t* d;
  ptrdiff_t t, b, step, ustep;
  float fu, fw, zero_below, ert;
  const HybridShaderFloat* sh;
  uint8_t* state;
  int* next;
  F4u* acc;
  // Pixels x0 .. x1 not done; returns how many were sampled, adds the rays cut.
  long long run(int x0, int x1, int& cut) const {
    long long n = 0;
    for (int x = find_open(next, x0); x <= x1; x = find_open(next, x + 1)) {
      ++n;
      const ptrdiff_t i = x * step;
      // FloatPath's plain compositing of this sample (and its cut test once stopped).
      const float v = mix_slice(d[t + i], d[t + i + ustep], d[b + i], d[b + i + ustep], fu, fw);
      if (v < zero_below) continue;
      const HybridShaderFloat::Sample cs = sh->sample(v);
      if (cs.opacity <= 0 || cs.alpha <= 0) continue;
      if (state[x] == kPending) {  // something after the stop is not transparent: a cut
        ++cut;
        state[x] = kDone, next[x] = x + 1;
        continue;
      }
      // sh.colour(cs, 1, 0): min(1, rgb*1 + ks*0) in double is min(1, rgb), exactly.
      const F4 c{std::min(1.0f, cs.rgb[0]), std::min(1.0f, cs.rgb[1]), std::min(1.0f, cs.rgb[2]), 1.0f};
      F4 o = acc[x];
      const float w = (1.0f - o[3]) * cs.alpha;  // RpcFloatAccum::add
      o += c * w;
      acc[x] = o;
      if (o[3] >= ert) state[x] = kPending;
    }
    return n;
  }
};

}  // namespace

void render_hybrid_classified(HybridClassified& cls, const HybridGeometry& g, const HybridShaderFloat& sh,
                              const RenderParams& rp, int threads, Image& base, RenderStats& stats) {
  const HybridClassified::Axis& ax = cls.axis(g.major(), threads);
  const int nu = g.n[0], nw = g.n[1], nm = g.n[2], Wd = g.width(), H = g.height();
  const bool flip_u = g.flip[0], flip_w = g.flip[1], flip_m = g.flip[2];
  const bool shading = cls.shaded();
  const F4* colour = cls.colour();
  const float* specular = cls.specular();
  const uint16_t* d = cls.volume().data.data();
  const AxisRows rows_of(ax, g);
  // Per-frame light of every normal code (the float shader's own formula, fed
  // the decoded normal as a unit gradient in the traversal frame).
  std::vector<float> shade_f, shade_s;
  if (shading) {
    const size_t n = size_t(HybridClassified::kZeroNormal) + 1;
    shade_f.resize(n), shade_s.resize(n);
    parallel_tiles(1, kCells + 1, 16, threads, [&](int, int, int y0, int, int y1) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < (y == kCells ? 1 : kCells); ++x) {
          const uint32_t code =
              y == kCells ? HybridClassified::kZeroNormal : uint32_t(y) << HybridClassified::kNormalBits | uint32_t(x);
          double f = 0, sp = 0;
          if (code == HybridClassified::kZeroNormal) {
            const double zero[3] = {0, 0, 0};
            sh.light(zero, 0.0, f, sp);
          } else {
            const auto nv = HybridClassified::decode_normal(code);
            const Vec3 nt = g.to_traversal(Vec3{nv[0], nv[1], nv[2]});
            const double gr[3] = {-nt[0], -nt[1], -nt[2]};
            sh.light(gr, 1.0, f, sp);
          }
          shade_f[code] = float(f), shade_s[code] = float(sp);
        }
    });
  }
  cls.correct(sh.alpha_exp);  // made once for the frames' sample length
  const float* factor = cls.factor();
  const F4* corrected = cls.corrected();
  const float ert = float(rp.ert_threshold);
  // Per slice: column and row offsets and fractions (one sample per slice, one ray per voxel).
  std::vector<int> cu(static_cast<size_t>(nm)), cw(static_cast<size_t>(nm));
  std::vector<float> fu(static_cast<size_t>(nm)), fw(static_cast<size_t>(nm));
  for (int t = 0; t < nm; ++t) {
    const double x = g.du * t, y = g.dw * t, fx = std::floor(x), fy = std::floor(y);
    cu[size_t(t)] = int(fx), cw[size_t(t)] = int(fy);
    fu[size_t(t)] = float(x - fx), fw[size_t(t)] = float(y - fy);
  }
  std::mutex mu;
  const int bands = std::max(1, std::min(H / 8, threads * 8));
  const int band_h = (H + bands - 1) / bands;
  parallel_tiles(
      1, H, band_h, threads,
      [&](int, int, int y0, int, int y1) {
        zero_rows(base, y0, y1);
        const int bh = y1 - y0;
        std::vector<int> next(size_t(bh) * (Wd + 1));  // skip links over opaque pixels, per row (+ sentinel)
        for (int y = 0; y < bh; ++y)
          for (int x = 0; x <= Wd; ++x) next[size_t(y) * (Wd + 1) + x] = x;
        std::vector<int> live(size_t(bh), Wd);
        std::vector<uint8_t> hit(size_t(bh) * Wd, 0);
        RenderStats st;
        RowPair rows(nu);
        std::vector<std::pair<int, int>> spans;
        for (int t = 0; t < nm; ++t) {
          const int s = flip_m ? nm - 1 - t : t;
          const HybridClassified::Slice& sl = ax.slices[size_t(s)];
          const float fut = fu[size_t(t)], fwt = fw[size_t(t)];
          const int cut = cu[size_t(t)], cwt = cw[size_t(t)];
          // The data box: columns c = a + cu in [0, n_u - 2], or n_u - 1 at fraction 0 (same for rows).
          const int c_hi = nu - 2 + (fut == 0), r_hi = nw - 2 + (fwt == 0);
          const int x_lo = std::max(0, -cut - g.a_min), x_hi = std::min(Wd - 1, c_hi - cut - g.a_min);
          if (x_lo > x_hi) continue;
          rows.clear();  // rows of the last slice
          const int b_lo = std::max(y0, -cwt - g.b_min), b_hi = std::min(y1 - 1, r_hi - cwt - g.b_min);
          // Does base row yy (in the data box and this band) have a pixel in lo .. hi that is not opaque?
          auto open = [&](int yy, int lo, int hi) {
            if (yy < b_lo || yy > b_hi || live[size_t(yy - y0)] == 0) return false;
            lo = std::max(lo, x_lo), hi = std::min(hi, x_hi);
            return lo <= hi && find_open(&next[size_t(yy - y0) * (Wd + 1)], lo) <= hi;
          };
          // Row rr of the slice, decoded where a pixel that reads it (base rows
          // rr - cw as the top row, rr - cw - 1 as the bottom one) is not opaque.
          auto decode = [&](int rr) -> RowBuffer& {
            bool fresh;
            RowBuffer& b = rows.get(rr, fresh);
            if (!fresh || rr < 0 || rr >= nw) return b;
            const int j = flip_w ? nw - 1 - rr : rr;
            const uint32_t r0 = sl.row_runs[size_t(j)], r1 = sl.row_runs[size_t(j) + 1];
            for (uint32_t k = 0; k < r1 - r0; ++k) {
              const uint32_t ri = flip_u ? r1 - 1 - k : r0 + k;  // ascending traversal columns
              const HybridClassified::Run run = sl.runs[ri];
              const int n = run.end - run.begin;
              const int c0 = flip_u ? nu - run.end : run.begin;
              const int lo = c0 - 1 - cut - g.a_min, hi = c0 + n - 1 - cut - g.a_min, yy = rr - cwt - g.b_min;
              if (!open(yy, lo, hi) && !open(yy - 1, lo, hi)) continue;
              b.runs.emplace_back(c0, c0 + n - 1);
              b.written.emplace_back(run.begin, run.end);
              const uint16_t* v = &sl.value[sl.run_voxel[ri]];
              F4* o = &b.px[size_t(run.begin) + 1];
              const uint32_t* h = &sl.normal[sl.run_voxel[ri]];
              const F4 one{1, 1, 1, 1};
              for (int q = 0; q < n; ++q) {
                const F4 c = colour[v[q]];
                const float f = shade_f[h[q]], sp = shade_s[h[q]] * specular[v[q]];
                F4 x = c * f + sp;  // the float shader's colour: min(1, rgb*f + ks*spec), then times alpha
                x = (x < one ? x : one) * c[3];
                x[3] = c[3];
                o[q] = x * factor[v[q]];  // alpha and colour corrected for the sample length
              }
            }
            return b;
          };
          if (b_lo <= b_hi) st.skipped += (long long)(b_hi - b_lo + 1) * (x_hi - x_lo + 1);
          for (int yy = b_lo; yy <= b_hi; ++yy) {
            const int y = yy - y0;
            if (live[size_t(y)] == 0) continue;
            const int rr = g.b_min + yy + cwt;
            int stopped = 0;
            auto sweep = [&](auto top, auto bot, ptrdiff_t off, ptrdiff_t step, ptrdiff_t ustep) {
              const RowPass<decltype(top)> pass{top,
                                                bot,
                                                off,
                                                step,
                                                ustep,
                                                fut,
                                                fwt,
                                                ert,
                                                reinterpret_cast<F4u*>(base.px(0, yy)),  // composited in place
                                                &hit[size_t(y) * Wd],
                                                &next[size_t(y) * (Wd + 1)]};
              for (const auto& sp : spans)
                st.samples += pass.run(std::max(sp.first, x_lo), std::min(sp.second, x_hi), stopped);
            };
            // Pixel x reads traversal columns c = a_min + x + cu and c + 1.
            if (shading) {  // the buffer entries off + dir*x and one further along dir
              const RowBuffer& top = decode(rr);
              const RowBuffer& bot = decode(rr + 1);
              if (top.runs.empty() && bot.runs.empty()) continue;
              auto listed = [](const RowBuffer& b) { return ListedRuns{b.runs.data(), b.runs.data() + b.runs.size()}; };
              merge_spans(listed(top), listed(bot), cut + g.a_min, spans);
              const ptrdiff_t dir = flip_u ? -1 : 1, off = flip_u ? nu - g.a_min - cut : g.a_min + cut + 1;
              sweep(DecodedRow{top.px.data()}, DecodedRow{bot.px.data()}, off, dir, dir);
            } else {  // the volume's voxels, as the runs path reads them (render_hybrid_runs)
              const EncodedRuns top = rows_of.runs(sl, rr), bot = rows_of.runs(sl, rr + 1);
              if (top.empty() && bot.empty()) continue;
              merge_spans(top, bot, cut + g.a_min, spans);
              const ptrdiff_t step = rows_of.step, col = ptrdiff_t(g.a_min + cut) * step;
              const ptrdiff_t tp = rows_of.start(s, rr) + col;
              const ptrdiff_t bp = fwt == 0 || rr + 1 >= nw ? tp : rows_of.start(s, rr + 1) + col;
              rows_of.prefetch(d, s, rr + 2, col, std::max(spans.front().first, x_lo),
                               std::min(spans.back().second, x_hi));
              sweep(TabledRow{d, tp, corrected}, TabledRow{d, bp, corrected}, 0, step, fut == 0 ? 0 : step);
            }
            live[size_t(y)] -= stopped;
            st.early_terminated += stopped;
          }
        }
        for (uint8_t h : hit) st.rays += h;
        st.skipped -= st.samples;
        const std::lock_guard<std::mutex> lock(mu);
        stats.add(st);
      },
      rp.progress);
}

uint16_t hybrid_runs_threshold(const HybridShaderFloat& sh) {
  // One LSB under zero_below: four voxels below it interpolate (u, then w, in
  // float) to at most their largest plus a few ulps, still below zero_below.
  const double t = std::floor(double(sh.zero_below) * 65535.0) - 1;
  return uint16_t(std::clamp(t, 0.0, 65535.0));
}

bool render_hybrid_runs(HybridClassified& cls, const HybridGeometry& g, const HybridShaderFloat& sh,
                        const RenderParams& rp, int threads, Image& base, RenderStats& stats) {
  const HybridClassified::Axis* axp = cls.try_axis(g.major(), threads);
  if (!axp) return false;
  const HybridClassified::Axis& ax = *axp;
  const uint16_t* d = cls.volume().data.data();
  const AxisRows rows_of(ax, g);
  const int nw = g.n[1], nm = g.n[2], Wd = g.width(), H = g.height();
  const bool flip_m = g.flip[2];
  const float ert = float(rp.ert_threshold);
  std::mutex mu;
  const int bands = std::max(1, std::min(H / 8, threads * 8));
  const int band_h = (H + bands - 1) / bands;
  // The data box of a parallel ray is its u-run (from a) met with its w-run
  // (from b): each is hybrid_data_box with the other axis held inside the box.
  // Each run is one interval of samples t, an interval of columns (rows) at
  // any t: slice t samples pixel x of row y when x is in [x_lo[t], x_hi[t]]
  // and t in [kw0[y], kw1[y]).
  std::vector<int> ku0(static_cast<size_t>(Wd)), ku1(static_cast<size_t>(Wd));
  std::vector<int> kw0(static_cast<size_t>(H)), kw1(static_cast<size_t>(H));
  for (int x = 0; x < Wd; ++x) hybrid_data_box(g, g.a_min + x, 0, g.du, 0.0, ku0[size_t(x)], ku1[size_t(x)]);
  for (int y = 0; y < H; ++y) hybrid_data_box(g, 0, g.b_min + y, 0.0, g.dw, kw0[size_t(y)], kw1[size_t(y)]);
  std::vector<int> x_lo(static_cast<size_t>(nm), Wd), x_hi(static_cast<size_t>(nm), -1);
  for (int x = 0; x < Wd; ++x)
    for (int t = ku0[size_t(x)]; t < ku1[size_t(x)]; ++t)
      x_lo[size_t(t)] = std::min(x_lo[size_t(t)], x), x_hi[size_t(t)] = std::max(x_hi[size_t(t)], x);
  parallel_tiles(
      1, H, band_h, threads,
      [&](int, int, int y0, int, int y1) {
        zero_rows(base, y0, y1);
        const int bh = y1 - y0;
        RenderStats st;
        // Per pixel its state; per row skip links over the pixels cut.
        std::vector<int> next(size_t(bh) * (Wd + 1));
        std::vector<uint8_t> state(size_t(bh) * Wd, kActive);
        std::vector<int> live(size_t(bh), 0);
        for (int y = 0; y < bh; ++y) {
          for (int x = 0; x <= Wd; ++x) next[size_t(y) * (Wd + 1) + x] = x;
          const int w0 = kw0[size_t(y0 + y)], w1 = kw1[size_t(y0 + y)];
          for (int x = 0; x < Wd; ++x) {
            const int k0 = std::max(ku0[size_t(x)], w0), k1 = std::min(ku1[size_t(x)], w1);
            if (k1 > k0) {
              ++st.rays, ++live[size_t(y)];
              st.skipped += k1 - k0;  // less the samples taken, below
            }
          }
        }
        std::vector<std::pair<int, int>> spans;
        for (int t = 0; t < nm; ++t) {
          const int s = flip_m ? nm - 1 - t : t;
          const HybridClassified::Slice& sl = ax.slices[size_t(s)];
          // Columns as TrilinSlice's (B = 1: offset floor(du*t), fraction du*t - offset).
          const double yu = g.du * t, cf = floor_inline(yu);
          const int cut = int(cf);
          const float fut = float(yu - cf);
          // Pixel x reads traversal columns c = a_min + cut + x and c + 1: the
          // volume's voxels at x*step and one step further from the row's
          // column a_min + cut. At fraction 0 the data box lets c be n_u - 1,
          // and column c + 1, weighted 0, need not exist: it reads c again,
          // which gives the same value (v + (v' - v)*0 is v for finite v').
          const ptrdiff_t step = rows_of.step, ustep = fut == 0 ? 0 : step;
          const ptrdiff_t col = ptrdiff_t(g.a_min + cut) * step;
          if (x_lo[size_t(t)] > x_hi[size_t(t)]) continue;
          for (int y = 0; y < bh; ++y) {
            if (live[size_t(y)] == 0 || t < kw0[size_t(y0 + y)] || t >= kw1[size_t(y0 + y)]) continue;
            float fwt;
            const int rr = trilin_row(g, g.b_min + y0 + y, t, fwt);  // as the post-classified path
            const EncodedRuns top = rows_of.runs(sl, rr), bot = rows_of.runs(sl, rr + 1);
            if (top.empty() && bot.empty()) continue;
            merge_spans(top, bot, cut + g.a_min, spans);
            // Rows rr and rr + 1 (rr again at fraction 0, as for the columns;
            // a row past the volume is then never read: the data box ends before).
            const ptrdiff_t tp = rows_of.start(s, rr) + col;
            const ptrdiff_t bp = fwt == 0 || rr + 1 >= nw ? tp : rows_of.start(s, rr + 1) + col;
            rows_of.prefetch(d, s, rr + 2, col, std::max(spans.front().first, x_lo[size_t(t)]),
                             std::min(spans.back().second, x_hi[size_t(t)]));
            const ValuePass pass{d,
                                 tp,
                                 bp,
                                 step,
                                 ustep,
                                 fut,
                                 fwt,
                                 sh.zero_below,
                                 ert,
                                 &sh,
                                 &state[size_t(y) * Wd],
                                 &next[size_t(y) * (Wd + 1)],
                                 reinterpret_cast<F4u*>(base.px(0, y0 + y))};  // composited in place
            int cut_rays = 0;
            for (const auto& sp : spans)
              st.samples +=
                  pass.run(std::max(sp.first, x_lo[size_t(t)]), std::min(sp.second, x_hi[size_t(t)]), cut_rays);
            live[size_t(y)] -= cut_rays;
            st.early_terminated += cut_rays;
          }
        }
        st.skipped -= st.samples;
        const std::lock_guard<std::mutex> lock(mu);
        stats.add(st);
      },
      rp.progress);
  return true;
}

}  // namespace vrw
