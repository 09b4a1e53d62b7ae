// The VF-Ray caster: convergence to the image-order caster, agreement with an
// independent brute-force reference, termination on rays through vertices
// and edges, degenerate and inverted cells, thread-count invariance, closed
// forms, and the --pixel trace.
#include <cstring>

#include "reference/error.h"
#include "reference/image_order.h"
#include "tests/vfray/vfray_test_util.h"

using namespace vfray_test;

namespace {

bool same_bits(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0;
}

double smooth_field(double x, double y, double z) {
  return 0.5 + 0.3 * std::sin(2.1 * x + 0.3) * std::cos(1.7 * y - 0.2) + 0.15 * std::sin(2.6 * z + 1.0);
}

// Opacity per unit reference length a such that the extinction per world
// unit is tau0 whatever the voxel size h: both casters then render one
// continuous integral as the grid is refined.
TransferFunction tf_for_spacing(double tau0, double h) {
  TransferFunction tf = tf_linear(1 - std::exp(-tau0 * h));
  return tf;
}

}  // namespace

// Metric: PSNR over RGB (compare_images) between VF-Ray on the tetrahedra and
// the image-order caster (unshaded, step 0.05 voxels, no early termination)
// on the same grid and TF, for a smooth field sampled at n = 9, 17, 33 over
// a fixed world box. The difference is the trilinear-versus-linear
// interpolation (second order in h) plus image order's own step error, so
// it must fall with h: we require PSNR to rise by at least 5 dB per halving
// and to reach 62 dB at n = 33 (measured 56.3, 63.5, 70.2 dB for 5 cells per
// cube and 51.5, 61.2, 69.3 dB for 6).
TEST(VfrayRender, ConvergesToImageOrderOnASplitGrid) {
  for (int per : {5, 6}) {
    double prev = 0;
    for (int n : {9, 17, 33}) {
      const double ext = 3.0, h = ext / (n - 1);
      const Volume vol = field_volume(n, ext, smooth_field, "smooth");
      const TetMesh mesh = tetrahedralize(vol, per);
      RenderParams p = params(64, 64, 30, 25, tf_for_spacing(1.2, h));
      p.ert_threshold = 1.0;
      p.step = 0.05;
      VfrayStats st;
      const Image a = render_vfray(mesh, p, {}, &st);
      EXPECT_EQ(st.walk_failures, 0);
      const Image b = render_image_order(vol, p);
      const double psnr = compare_images(a, b).psnr;
      std::printf("split %d, n = %2d: VF-Ray vs image order PSNR %.2f dB\n", per, n, psnr);
      if (prev > 0) {
        EXPECT_GT(psnr, prev + 5.0) << "n = " << n;
      }
      prev = psnr;
    }
    EXPECT_GT(prev, 62.0);
  }
}

// Brute force with 1/1500 of the view diagonal per step (midpoint rule): its
// error is first order in the step, about 1e-3 here; VF-Ray's own stated
// bound is reported per image. Bound: PSNR >= 65 dB and max channel error
// below 0.01 (measured 81.8 dB, 0.0022).
TEST(VfrayRender, AgreesWithBruteForceOnBluntFin) {
  const TetMesh mesh = read_off(data("bluntfin_q0density.off"));
  RenderParams p = params(40, 40, 35, 25, tf_linear(0.35));
  p.ert_threshold = 1.0;
  p.view.zoom = 1.6;
  VfrayStats st;
  const Image a = render_vfray(mesh, p, {}, &st);
  EXPECT_EQ(st.walk_failures, 0);
  const BruteForce bf(mesh);
  const Volume frame = frame_volume(mesh);
  const Image b = bf.render(p, Camera(frame, p.view).diagonal() / 1500);
  const CompareResult c = compare_images(a, b);
  std::printf("Blunt Fin: VF-Ray vs brute force PSNR %.2f dB, max error %.4f; VF-Ray integral bound %.2e\n", c.psnr,
              c.max_error, st.lighting_error_bound);
  EXPECT_GT(c.psnr, 65.0);
  EXPECT_LT(c.max_error, 0.01);
}

// A split grid with a cylindrical hole and a notch: rays enter and leave the
// mesh several times; their segments must be composited in depth order.
// Bound: PSNR >= 60 dB, max error below 0.01 (measured 70.0 dB, 0.0027).
TEST(VfrayRender, AgreesWithBruteForceOnNonConvexMesh) {
  const int n = 13;
  const Volume vol = field_volume(n, 3.0, smooth_field, "holed");
  const TetMesh full = tetrahedralize(vol, 5);
  const TetMesh mesh = carve(full, [](double x, double, double z) {
    const bool hole = (x - 1.5) * (x - 1.5) + (z - 1.5) * (z - 1.5) < 0.8 * 0.8;
    const bool notch = x > 2.2 && z < 0.9;
    return !hole && !notch;
  });
  ASSERT_LT(mesh.lc.size(), full.lc.size());
  RenderParams p = params(48, 48, 70, 15, tf_linear(0.5));
  p.ert_threshold = 1.0;
  p.tf.opacity = PiecewiseLinear({{0.0, 0.02}, {1.0, 0.6}}, "opacity");
  VfrayStats st;
  const Image a = render_vfray(mesh, p, {}, &st);
  EXPECT_EQ(st.walk_failures, 0);
  EXPECT_GT(st.multi_segment_pixels, 200);
  const BruteForce bf(mesh);
  const Image b = bf.render(p, Camera(frame_volume(mesh), p.view).diagonal() / 3000);
  const CompareResult c = compare_images(a, b);
  std::printf("holed mesh: %lld pixels with several segments; VF-Ray vs brute force PSNR %.2f dB, max error %.4f\n",
              st.multi_segment_pixels, c.psnr, c.max_error);
  EXPECT_GT(c.psnr, 60.0);
  EXPECT_LT(c.max_error, 0.01);
  // Depth order matters: at the multi-segment pixel where it matters most,
  // the traced segments composited front to back match brute force, and
  // back to front they do not.
  double best_gap = 0, fwd_err = 0, rev_err = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const Trace tr = trace_pixel(mesh, p, {}, x, y);
      if (tr.segments.size() < 2) continue;
      for (size_t i = 1; i < tr.segments.size(); ++i)
        EXPECT_GE(tr.segments[i].steps.front().t_in, tr.segments[i - 1].steps.back().t_out - 1e-4);
      // Back to front: the farther segment treated as the nearer one.
      double C[3] = {0, 0, 0}, A = 0;
      for (size_t i = tr.segments.size(); i-- > 0;) {
        const float* s = tr.segments[i].rgba;
        for (int c = 0; c < 3; ++c) C[c] += (1 - A) * s[c];
        A += (1 - A) * s[3];
      }
      const float* ref = b.px(x, y);
      double gap = 0, fe = 0, re = 0;
      for (int c = 0; c < 3; ++c) {
        gap = std::max(gap, std::fabs(C[c] - tr.rgba[c]));
        fe = std::max(fe, std::fabs(double(tr.rgba[c]) - ref[c]));
        re = std::max(re, std::fabs(C[c] - ref[c]));
      }
      if (gap > best_gap) best_gap = gap, fwd_err = fe, rev_err = re;
    }
  std::printf("worst-ordered pixel: front-to-back error %.4f, back-to-front error %.4f\n", fwd_err, rev_err);
  EXPECT_LT(fwd_err, 0.01);
  EXPECT_GT(rev_err, 0.03);
}

// A constant field in an n^3 grid with pixel centres exactly on vertices and
// edges (axis view, odd image size, 2 pixels per voxel), and along the cube's
// main diagonal (the 6-split's diagonal edges then project to points): every
// walk terminates, no walk fails, and each pixel's opacity is the closed
// form 1 - exp(-tau L) for the chord L through the box.
TEST(VfrayRender, RaysThroughVerticesAndEdgesTerminate) {
  const int n = 5;
  const Volume vol = field_volume(n, 4.0, [](double, double, double) { return 0.5; });
  const double tau0 = 0.3;  // per world unit (= per voxel here)
  TransferFunction tf;
  tf.opacity = PiecewiseLinear(1 - std::exp(-tau0));
  for (int per : {5, 6}) {
    const TetMesh mesh = tetrahedralize(vol, per);
    const double D = 4 * std::sqrt(3.0);
    struct View {
      double az, el;
      int w;
      double zoom;
    };
    const View views[] = {{0, 0, 33, D / (0.5 * 33)},   // pixel pitch 0.5: centres on vertices and edge midpoints
                          {90, 0, 33, D / (0.5 * 33)},  // the same along x
                          {45, std::atan(1 / std::sqrt(2.0)) * 180 / M_PI, 41, 1.0},  // along the diagonal
                          {45, 0, 35, D / (0.5 * 35 * std::sqrt(2.0))}};
    for (const View& v : views) {
      RenderParams p = params(v.w, v.w, v.az, v.el, tf);
      p.view.zoom = v.zoom;
      p.ert_threshold = 1.0;
      VfrayStats st;
      const Image img = render_vfray(mesh, p, {}, &st);
      EXPECT_EQ(st.walk_failures, 0) << "split " << per << " az " << v.az;
      const Camera cam(frame_volume(mesh), p.view);
      int checked = 0, covered = 0;
      for (int y = 0; y < v.w; ++y)
        for (int x = 0; x < v.w; ++x) {
          // Chord of the ray through the box [0,4]^3, and whether it is a
          // silhouette case (a ray shifted by 0.01 pixel would change it).
          auto chord = [&](double dx, double dy) {
            const Ray r = cam.ray(x, y);
            const Vec3 o = r.origin + cam.right() * (dx * cam.pixel_size()) + cam.down() * (dy * cam.pixel_size());
            double t0 = -1e300, t1 = 1e300;
            for (int a = 0; a < 3; ++a) {
              if (std::fabs(r.direction[a]) < 1e-12) {
                if (o[a] < 0 || o[a] > 4) return 0.0;
                continue;
              }
              double a0 = (0 - o[a]) / r.direction[a], a1 = (4 - o[a]) / r.direction[a];
              if (a0 > a1) std::swap(a0, a1);
              t0 = std::max(t0, a0);
              t1 = std::min(t1, a1);
            }
            return std::max(0.0, t1 - t0);
          };
          const double L = chord(0, 0);
          const float* px = img.px(x, y);
          covered += px[3] > 0;
          bool edge = false;
          for (double d : {-0.01, 0.01})
            edge |= (chord(d, 0) > 1e-9) != (L > 1e-9) || (chord(0, d) > 1e-9) != (L > 1e-9) ||
                    std::fabs(chord(d, 0) - L) > 0.05 || std::fabs(chord(0, d) - L) > 0.05;
          if (edge) continue;
          ++checked;
          EXPECT_NEAR(px[3], 1 - std::exp(-tau0 * L), 2e-5)
              << "split " << per << " az " << v.az << " pixel " << x << "," << y;
        }
      EXPECT_GT(checked, v.w * v.w / 4);
      if (v.az == 0) {
        EXPECT_EQ(covered, 8 * 8);  // centres 12.5..20.5 across the box: half-open coverage
      }
    }
  }
}

// Zero-volume cells: a grid layer collapsed onto the previous one leaves a
// slab of flat cells; rays cross it with no length and nothing else changes.
TEST(VfrayRender, ZeroVolumeCellsRender) {
  const Volume vol = field_volume(5, 4.0, [](double, double, double) { return 0.5; });
  TetMesh mesh = tetrahedralize(vol, 5);
  for (Vertex& v : mesh.lv)
    if (v.z == 4.0f) v.z = 3.0f;  // the top layer onto the one below: flat cells on the boundary
  MeshOptions mo;
  mo.window_given = true;
  mo.scalars_normalised = true;
  mo.unit_length = 1;
  TetMesh flat;
  flat.name = "collapsed";
  flat.lv = mesh.lv;
  for (const Cell& c : mesh.lc) flat.lc.push_back({c.v, {-1, -1, -1, -1}});
  finish_mesh(flat, mo);
  EXPECT_EQ(flat.zero_volume_cells, 5u * 16);
  TransferFunction tf;
  tf.opacity = PiecewiseLinear(1 - std::exp(-0.3));
  for (double az : {0.0, 20.0}) {
    RenderParams p = params(33, 33, az, 10, tf);
    p.view.zoom = 4 * std::sqrt(3.0) / (0.5 * 33);
    p.ert_threshold = 1;
    VfrayStats st;
    const Image img = render_vfray(flat, p, {}, &st);
    EXPECT_EQ(st.walk_failures, 0);
    if (az == 0) {
      // Looking along z (elevation 10 tilts it): the box is now 3 deep.
      const float* c = img.px(16, 16);
      const double L = 3.0 / std::cos(10 * M_PI / 180);
      EXPECT_NEAR(c[3], 1 - std::exp(-0.3 * L), 1e-4);
    }
  }
}

// Orientation never matters: tetraMesh (half its cells negative) with every
// cell made positive, and post with every cell made negative, render to the
// same bits as the originals.
TEST(VfrayRender, NegativelyOrientedCellsRenderIdentically) {
  for (const char* f : {"tetraMesh.vtk", "post.vtk"}) {
    const TetMesh m = read_vtk(data(f));
    TetMesh inv;
    inv.name = m.name + " inverted";
    inv.lv = m.lv;
    for (size_t c = 0; c < m.lc.size(); ++c) {
      Cell x{m.lc[c].v, {-1, -1, -1, -1}};
      // tetraMesh: make every cell positive; post: make every cell negative.
      if (std::string(f) == "post.vtk" || signed_volume6(m, m.lc[c]) < 0) std::swap(x.v[0], x.v[1]);
      inv.lc.push_back(x);
    }
    MeshOptions mo;
    mo.window_given = true;
    mo.window_lo = 0;
    mo.window_hi = 1;
    mo.scalars_normalised = true;
    mo.unit_length = m.unit_length;
    finish_mesh(inv, mo);
    EXPECT_NE(inv.negative_cells, m.negative_cells);
    const RenderParams p = params(48, 40, 30, 20, tf_linear(0.4));
    VfrayStats sa, sb;
    const Image a = render_vfray(m, p, {}, &sa), b = render_vfray(inv, p, {}, &sb);
    EXPECT_TRUE(same_bits(a, b)) << f;
    EXPECT_EQ(sa.walk_failures, 0);
    EXPECT_GT(sa.base.rays, 100);
  }
}

TEST(VfrayRender, BitIdenticalForAnyThreadCountAndFaceBuffer) {
  const TetMesh mesh = read_off(data("bluntfin_q0density.off"));
  RenderParams p = params(80, 72, 40, 30, tf_linear(0.3));
  VfrayParams vp;
  for (Precision pr : {Precision::kFloat, Precision::kDouble}) {
    vp.precision = pr;
    vp.face_buffer = 1024;
    p.threads = 1;
    const Image one = render_vfray(mesh, p, vp);
    p.threads = 2;
    const Image two = render_vfray(mesh, p, vp);
    p.threads = 3;
    const Image three = render_vfray(mesh, p, vp);
    vp.face_buffer = 0;
    const Image nofb = render_vfray(mesh, p, vp);
    vp.face_buffer = 16;  // thrashing buffer
    const Image small = render_vfray(mesh, p, vp);
    EXPECT_TRUE(same_bits(one, two));
    EXPECT_TRUE(same_bits(one, three));
    EXPECT_TRUE(same_bits(one, nofb));
    EXPECT_TRUE(same_bits(one, small));
  }
}

// Skipping the lighting integral of cells in the TF's transparent range at
// the bottom is exact: the same bits as integrating every cell, in both
// precisions, with a TF that is transparent over its lower part (where many
// Blunt Fin cells lie) and, as a control, one with no transparent range.
TEST(VfrayRender, SkippingTransparentCellsChangesNoBit) {
  const TetMesh mesh = read_off(data("bluntfin_q0density.off"));
  TransferFunction tf = tf_linear(0.5);
  tf.opacity = PiecewiseLinear({{0.0, 0.0}, {0.15, 0.0}, {1.0, 0.6}}, "test opacity");
  for (Precision pr : {Precision::kFloat, Precision::kDouble}) {
    VfrayParams vp;
    vp.precision = pr;
    RenderParams p = params(80, 72, 40, 30, tf);
    VfrayStats on, off;
    vp.skip_transparent = true;
    const Image a = render_vfray(mesh, p, vp, &on);
    vp.skip_transparent = false;
    const Image b = render_vfray(mesh, p, vp, &off);
    EXPECT_TRUE(same_bits(a, b));
    EXPECT_GT(on.base.skipped, on.base.samples / 10);  // the skip really ran on a good share of the cells
    EXPECT_EQ(off.base.skipped, 0);
    EXPECT_EQ(on.base.samples, off.base.samples);
    double alpha = 0;
    for (size_t i = 3; i < a.rgba.size(); i += 4) alpha += a.rgba[i];
    EXPECT_GT(alpha / double(a.width * a.height), 0.05);  // and the image is not empty
    p.tf = tf_linear(0.5);  // opacity rising from 0: no transparent range, nothing to skip
    vp.skip_transparent = true;
    render_vfray(mesh, p, vp, &on);
    EXPECT_EQ(on.base.skipped, 0);
  }
}

// The single-precision path against the double one: the SPE-style float
// arithmetic costs less than a grey level.
TEST(VfrayRender, FloatPathCloseToDouble) {
  const TetMesh mesh = read_off(data("bluntfin_q0density.off"));
  const RenderParams p = params(96, 96, 25, 20, tf_linear(0.4));
  VfrayParams vd;
  vd.precision = Precision::kDouble;
  VfrayStats sf;
  const Image f = render_vfray(mesh, p, {}, &sf), d = render_vfray(mesh, p, vd);
  const CompareResult c = compare_images(f, d);
  std::printf("Blunt Fin float vs double: PSNR %.2f dB, max error %.2e\n", c.psnr, c.max_error);
  EXPECT_GT(c.psnr, 100.0);
  EXPECT_LT(c.max_error, 1e-4);
}

// MIP and weighted sum of a linear ramp s = x/4 over the box, seen along z:
// the maximum along each ray is its own s, and the integral is 4 s.
TEST(VfrayRender, MipAndWeightedSumClosedForms) {
  const Volume vol = field_volume(5, 4.0, [](double x, double, double) { return x / 4; });
  const TetMesh mesh = tetrahedralize(vol, 6);
  RenderParams p = params(33, 33, 0, 0, tf_linear(0.5));
  p.view.zoom = 4 * std::sqrt(3.0) / (0.5 * 33);
  const Camera cam(frame_volume(mesh), p.view);
  for (Projection pr : {Projection::kMip, Projection::kWeightedSum}) {
    p.projection = pr;
    const Image img = render_vfray(mesh, p);
    for (int y = 13; y <= 19; ++y)
      for (int x = 13; x <= 19; ++x) {
        const double s = (x + 0.5 - 12.5) * 0.5 / 4;  // world x of the pixel centre / 4
        const double want = pr == Projection::kMip ? s : std::min(1.0, 4 * s / cam.diagonal());
        EXPECT_NEAR(img.px(x, y)[0], want, 1e-5) << x << "," << y;
      }
  }
}

// The trace reproduces the rendered pixel, its cells chain (each entry is the
// previous exit) and its lengths add up to the chord.
TEST(VfrayRender, PixelTraceChainsCells) {
  const TetMesh mesh = read_off(data("bluntfin_q0density.off"));
  RenderParams p = params(64, 64, 35, 25, tf_linear(0.3));
  p.view.zoom = 1.6;
  const Image img = render_vfray(mesh, p);
  int traced = 0;
  for (int y = 8; y < 64; y += 9)
    for (int x = 5; x < 64; x += 7) {
      const Trace tr = trace_pixel(mesh, p, {}, x, y);
      for (int c = 0; c < 4; ++c) EXPECT_EQ(tr.rgba[c], img.px(x, y)[c]);
      for (const auto& s : tr.segments) {
        EXPECT_FALSE(s.failed);
        ASSERT_FALSE(s.steps.empty());
        EXPECT_EQ(s.steps.back().next_cell, -1);
        for (size_t i = 1; i < s.steps.size(); ++i) {
          EXPECT_EQ(s.steps[i].cell, s.steps[i - 1].next_cell);
          EXPECT_EQ(s.steps[i].t_in, s.steps[i - 1].t_out);
          EXPECT_GE(s.steps[i].t_out, s.steps[i].t_in);
        }
        ++traced;
      }
    }
  EXPECT_GT(traced, 20);
  EXPECT_THROW(trace_pixel(mesh, p, {}, 64, 0), vrw::Error);
}

// Early termination with the lighting integrals batched behind the walk: with an opaque TF
// every traced segment stops at its first cell whose accumulated opacity reaches the
// threshold (or where the ray leaves the mesh), whichever batch position that cell has, the
// trace reproduces the pixel, and the samples counted are the cells the traces integrated.
TEST(VfrayRender, EarlyTerminationStopsAtTheFirstOpaqueCell) {
  const TetMesh mesh = read_off(data("bluntfin_q0density.off"));
  RenderParams p = params(40, 40, 35, 25, tf_linear(0.9));
  p.view.zoom = 1.6;
  p.ert_threshold = 0.95;
  VfrayStats st;
  const Image img = render_vfray(mesh, p, {}, &st);
  ASSERT_GT(st.base.early_terminated, 100);
  long long steps = 0;
  std::vector<size_t> stop_at(16, 0);  // the stopping cell's index mod 16: every batch position
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const Trace tr = trace_pixel(mesh, p, {}, x, y);
      for (int c = 0; c < 4; ++c) ASSERT_EQ(tr.rgba[c], img.px(x, y)[c]) << x << "," << y;
      for (const auto& s : tr.segments) {
        ASSERT_FALSE(s.steps.empty());
        steps += (long long)s.steps.size();
        for (size_t i = 0; i + 1 < s.steps.size(); ++i) ASSERT_LT(s.steps[i].accumulated, p.ert_threshold);
        if (s.steps.back().next_cell >= 0) {
          EXPECT_GE(s.steps.back().accumulated, p.ert_threshold) << x << "," << y;
          ++stop_at[(s.steps.size() - 1) % 16];
        }
      }
    }
  EXPECT_EQ(steps, st.base.samples);
  for (size_t r = 0; r < stop_at.size(); ++r) EXPECT_GT(stop_at[r], 0u) << r;
}

TEST(VfrayRender, MemoryAccountingAndRefusedOptions) {
  const TetMesh mesh = read_vtk(data("post.vtk"));
  RenderParams p = params(50, 30, 10, 10, tf_linear(0.3));
  VfrayStats st;
  render_vfray(mesh, p, {}, &st);
  {
    // At a useful image size neighbouring rays of a visible set reuse faces.
    RenderParams big = p;
    big.view.width = big.view.height = 256;
    VfrayStats sb;
    render_vfray(mesh, big, {}, &sb);
    EXPECT_GT(sb.face_buffer_hits, 2 * sb.face_buffer_misses);
  }
  EXPECT_EQ(st.bytes_lc, 32u * 8750);
  EXPECT_EQ(st.bytes_lc_links, 32u * 8750);
  EXPECT_EQ(st.bytes_lv, 16u * 2288);
  EXPECT_EQ(st.bytes_image, 16u * 50 * 30);
  EXPECT_EQ(st.bytes_projected, 16u * 2288);
  EXPECT_GT(st.bytes_face_buffer, 0u);
  EXPECT_EQ(st.bytes_total(), st.bytes_lv + st.bytes_lc + st.bytes_lc_links + st.bytes_lext + st.bytes_projected +
                                  st.bytes_visible + st.bytes_face_buffer + st.bytes_tables + st.bytes_segments +
                                  st.bytes_image);
  RenderParams q = p;
  q.shading = true;
  EXPECT_THROW(render_vfray(mesh, q), vrw::Error);
  q = p;
  q.projection = Projection::kFirstOpaque;
  EXPECT_THROW(render_vfray(mesh, q), vrw::Error);
  VfrayParams vp;
  vp.face_buffer = 1000;
  EXPECT_THROW(render_vfray(mesh, p, vp), vrw::Error);
}

// Perspective: the same walk from an eye point; agrees with brute force
// (bound 60 dB; measured 74.6 dB).
TEST(VfrayRender, PerspectiveAgreesWithBruteForce) {
  const Volume vol = field_volume(9, 3.0, smooth_field, "smooth");
  const TetMesh mesh = tetrahedralize(vol, 5);
  RenderParams p = params(40, 40, 20, 30, tf_linear(0.4));
  p.view.perspective = true;
  p.view.distance = 1.2;
  p.ert_threshold = 1;
  VfrayStats st;
  const Image a = render_vfray(mesh, p, {}, &st);
  EXPECT_EQ(st.walk_failures, 0);
  const Image b = BruteForce(mesh).render(p, Camera(frame_volume(mesh), p.view).diagonal() / 2000);
  const CompareResult c = compare_images(a, b);
  std::printf("perspective: VF-Ray vs brute force PSNR %.2f dB, max error %.4f\n", c.psnr, c.max_error);
  EXPECT_GT(c.psnr, 60.0);
}
