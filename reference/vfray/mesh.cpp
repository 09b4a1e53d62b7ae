#include "reference/vfray/mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "reference/error.h"

namespace vrw::vfray {

double TetMesh::normalize(double v) const {
  if (window_hi == window_lo) return 0.0;
  const double t = (v - window_lo) / (window_hi - window_lo);
  return t < 0 ? 0 : (t > 1 ? 1 : t);
}

nlohmann::json TetMesh::to_json() const {
  return {
      {"name", name},
      {"scalar", scalar_name},
      {"vertices", lv.size()},
      {"cells", lc.size()},
      {"external_faces", lext.size()},
      {"interior_faces", interior_faces},
      {"zero_volume_cells", zero_volume_cells},
      {"negative_cells", negative_cells},
      {"window", {window_lo, window_hi}},
      {"bbox_min", bbox_min},
      {"bbox_max", bbox_max},
      {"unit_length", unit_length},
      {"preprocess_seconds", preprocess_seconds},
      {"bytes", {{"L_v", bytes_lv()}, {"L_c", bytes_lc()}, {"L_c_links", bytes_lc_links()}, {"L_ext", bytes_lext()}}}};
}

double signed_volume6(const TetMesh& m, const Cell& c) {
  const Vertex &a = m.lv[size_t(c.v[0])], &b = m.lv[size_t(c.v[1])], &d = m.lv[size_t(c.v[2])],
               &e = m.lv[size_t(c.v[3])];
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
  const double vx = double(d.x) - a.x, vy = double(d.y) - a.y, vz = double(d.z) - a.z;
  const double wx = double(e.x) - a.x, wy = double(e.y) - a.y, wz = double(e.z) - a.z;
  return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

namespace {

// Boundary faces get one outward direction per connected piece of the
// boundary surface: neighbouring faces (sharing an edge used by exactly two
// boundary faces) must run that edge in opposite directions, and each piece
// takes the direction most of its cells' volume agrees with. A zero-volume
// or sliver cell on the boundary therefore cannot point its face the wrong
// way, which would start a ray walk from the wrong end of a segment.
void orient_boundary(TetMesh& m) {
  const size_t ne = m.lext.size();
  if (ne == 0) return;
  auto face_vert = [&](size_t f, int i) {
    const ExtFace e = m.lext[f];
    return m.lc[e.cell()].v[size_t(kFaceVerts[e.face()][i])];
  };
  // Directed edges (canonical face order), sorted by undirected key.
  struct Edge {
    uint64_t key;
    uint32_t face;
    uint32_t forward;  // 1 when the face runs the edge from the smaller index to the larger
  };
  std::vector<Edge> edges;
  edges.reserve(ne * 3);
  for (size_t f = 0; f < ne; ++f)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = uint32_t(face_vert(f, i)), b = uint32_t(face_vert(f, (i + 1) % 3));
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      edges.push_back({(uint64_t(lo) << 32) | hi, uint32_t(f), a < b ? 1u : 0u});
    }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });
  // Up to three links per face: (other face, whether the flips must differ).
  std::vector<std::array<int32_t, 3>> link(ne, {-1, -1, -1});
  std::vector<uint8_t> nlink(ne, 0), differ(ne * 3, 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 2) {  // manifold boundary edge; others (non-manifold) do not link
      const Edge &x = edges[i], &y = edges[i + 1];
      // Same direction in canonical order: consistent only if exactly one is flipped.
      const uint8_t d = x.forward == y.forward;
      if (nlink[x.face] < 3 && nlink[y.face] < 3) {
        differ[x.face * 3 + nlink[x.face]] = d;
        link[x.face][nlink[x.face]++] = int32_t(y.face);
        differ[y.face * 3 + nlink[y.face]] = d;
        link[y.face][nlink[y.face]++] = int32_t(x.face);
      }
    }
    i = j;
  }
  std::vector<Edge>().swap(edges);
  std::vector<int8_t> rel(ne, -1);
  std::vector<uint32_t> comp, queue;
  for (size_t seed = 0; seed < ne; ++seed) {
    if (rel[seed] >= 0) continue;
    comp.clear();
    queue.assign(1, uint32_t(seed));
    rel[seed] = 0;
    bool consistent = true;
    while (!queue.empty()) {
      const uint32_t f = queue.back();
      queue.pop_back();
      comp.push_back(f);
      for (int k = 0; k < nlink[f]; ++k) {
        const uint32_t g = uint32_t(link[f][size_t(k)]);
        const int8_t want = int8_t(rel[f] ^ differ[f * 3 + size_t(k)]);
        if (rel[g] < 0) {
          rel[g] = want;
          queue.push_back(g);
        } else if (rel[g] != want) {
          consistent = false;  // non-orientable piece: fall back to each cell's own sign
        }
      }
    }
    // Vote weighted by |volume|: flip_f = rel_f ^ c.
    double agree0 = 0, agree1 = 0;
    for (uint32_t f : comp) {
      const double v = signed_volume6(m, m.lc[m.lext[f].cell()]);
      const int desired = v < 0 ? 1 : 0;
      (rel[f] == desired ? agree0 : agree1) += std::fabs(v);
    }
    const int c = agree1 > agree0 ? 1 : 0;
    for (uint32_t f : comp) {
      int flip = rel[f] ^ c;
      if (!consistent) flip = signed_volume6(m, m.lc[m.lext[f].cell()]) < 0 ? 1 : 0;
      m.lext[f].code = (m.lext[f].code & 0x7fffffffu) | (uint32_t(flip) << 31);
    }
  }
}

}  // namespace

void build_connectivity(TetMesh& m) {
  const size_t nv = m.lv.size(), nt = m.lc.size();
  if (nt > kMaxCells)
    throw input_error(m.name, "too many cells (" + std::to_string(nt) + ", at most " + std::to_string(kMaxCells) + ")");
  auto face_of = [&](uint32_t f, uint32_t out[3]) {
    const Cell& c = m.lc[f >> 2];
    const int j = int(f & 3);
    for (int i = 0; i < 3; ++i) out[i] = uint32_t(c.v[size_t(kFaceVerts[j][i])]);
  };
  // Counting sort of the 4n faces by their smallest vertex: O(n) and 16 bytes
  // per cell of scratch, the least a face table can take.
  std::vector<uint32_t> start(nv + 1, 0);
  for (uint32_t f = 0; f < 4 * nt; ++f) {
    uint32_t v[3];
    face_of(f, v);
    ++start[std::min({v[0], v[1], v[2]}) + 1];
  }
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<uint32_t> bucket(4 * nt);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t f = 0; f < 4 * nt; ++f) {
      uint32_t v[3];
      face_of(f, v);
      bucket[fill[std::min({v[0], v[1], v[2]})]++] = f;
    }
  }
  m.lext.clear();
  m.interior_faces = 0;
  m.lc_links.assign(4 * nt, 0);
  // Face f0 of one cell is face f1 of the other: each slot of the first cell's face vertices in
  // the second, the second's off-face slot (f1) in the first's off-face slot f0, and the
  // second's off-face vertex.
  auto link = [&](uint32_t f0, uint32_t f1) {
    const Cell &a = m.lc[f0 >> 2], &b = m.lc[f1 >> 2];
    uint32_t code = (f1 & 3) << (2 * (f0 & 3));
    for (uint32_t s = 0; s < 4; ++s) {
      const int32_t x = a.v[s];  // one of b's slots holds it (s != f0): no branch needed to find which
      if (s != (f0 & 3)) code |= uint32_t((b.v[1] == x) | (b.v[2] == x) * 2 | (b.v[3] == x) * 3) << (2 * s);
    }
    m.lc_links[f0] = code | uint64_t(uint32_t(b.v[f1 & 3])) << 32;
  };
  std::vector<std::pair<uint64_t, uint32_t>> keyed;  // (other two vertices, face), one bucket at a time
  for (size_t v = 0; v < nv; ++v) {
    const uint32_t b0 = start[v], b1 = start[v + 1];
    if (b0 == b1) continue;
    keyed.clear();
    for (uint32_t i = b0; i < b1; ++i) {
      uint32_t w[3];
      face_of(bucket[i], w);
      std::sort(w, w + 3);
      keyed.emplace_back((uint64_t(w[1]) << 32) | w[2], bucket[i]);
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < keyed.size();) {
      size_t j = i;
      while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
      if (j - i > 2) {
        const uint64_t k = keyed[i].first;
        throw input_error(
            m.name, "face (" + std::to_string(v) + ", " + std::to_string(k >> 32) + ", " +
                        std::to_string(k & 0xffffffffu) + ") is shared by " + std::to_string(j - i) + " cells (" +
                        std::to_string(keyed[i].second >> 2) + ", " + std::to_string(keyed[i + 1].second >> 2) + ", " +
                        std::to_string(keyed[i + 2].second >> 2) + ", ...); at most two may share a face");
      }
      const uint32_t f0 = keyed[i].second;
      if (j - i == 2) {
        const uint32_t f1 = keyed[i + 1].second;
        m.lc[f0 >> 2].n[f0 & 3] = int32_t(f1 >> 2);
        m.lc[f1 >> 2].n[f1 & 3] = int32_t(f0 >> 2);
        link(f0, f1);
        link(f1, f0);
        ++m.interior_faces;
      } else {
        m.lc[f0 >> 2].n[f0 & 3] = -1;
        m.lext.push_back({f0});
      }
      i = j;
    }
  }
  std::vector<uint32_t>().swap(bucket);
  std::vector<uint32_t>().swap(start);
  m.lext.shrink_to_fit();
  orient_boundary(m);
}

void finish_mesh(TetMesh& m, const MeshOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string& what = m.name;
  if (m.lv.size() < 4)
    throw input_error(what, "a mesh needs at least 4 vertices (has " + std::to_string(m.lv.size()) + ")");
  if (m.lc.empty()) throw input_error(what, "the mesh has no cells");
  if (m.lv.size() > size_t(std::numeric_limits<int32_t>::max()))
    throw input_error(what, "too many vertices (" + std::to_string(m.lv.size()) + ")");
  const size_t nv = m.lv.size();
  for (size_t i = 0; i < nv; ++i) {
    const Vertex& p = m.lv[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw input_error(what, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    if (!std::isfinite(p.s)) throw input_error(what, "vertex " + std::to_string(i) + " has a non-finite scalar");
  }
  for (size_t c = 0; c < m.lc.size(); ++c) {
    const auto& v = m.lc[c].v;
    for (int i = 0; i < 4; ++i) {
      if (v[size_t(i)] < 0 || size_t(v[size_t(i)]) >= nv)
        throw input_error(what, "cell " + std::to_string(c) + " has vertex index " + std::to_string(v[size_t(i)]) +
                                    " out of range [0, " + std::to_string(nv - 1) + "]");
      for (int j = 0; j < i; ++j)
        if (v[size_t(i)] == v[size_t(j)])
          throw input_error(what, "cell " + std::to_string(c) + " repeats vertex " + std::to_string(v[size_t(i)]));
    }
  }
  // Scalar window and normalisation.
  if (opt.window_given) {
    if (!std::isfinite(opt.window_lo) || !std::isfinite(opt.window_hi) || opt.window_hi < opt.window_lo)
      throw param_error("scalar window must be finite with lo <= hi");
    m.window_lo = opt.window_lo;
    m.window_hi = opt.window_hi;
  } else {
    double lo = m.lv[0].s, hi = m.lv[0].s;
    for (const Vertex& p : m.lv) lo = std::min(lo, double(p.s)), hi = std::max(hi, double(p.s));
    m.window_lo = lo;
    m.window_hi = hi;
  }
  if (opt.scalars_normalised) {
    for (const Vertex& p : m.lv)
      if (!(p.s >= 0 && p.s <= 1)) throw input_error(what, "normalised scalar outside [0, 1]");
  } else {
    for (Vertex& p : m.lv) p.s = float(m.normalize(p.s));
  }
  // Bounding box and the opacity unit length.
  std::array<double, 3> lo{m.lv[0].x, m.lv[0].y, m.lv[0].z}, hi = lo;
  for (const Vertex& p : m.lv) {
    const double q[3] = {p.x, p.y, p.z};
    for (int a = 0; a < 3; ++a)
      lo[size_t(a)] = std::min(lo[size_t(a)], q[a]), hi[size_t(a)] = std::max(hi[size_t(a)], q[a]);
  }
  m.bbox_min = lo;
  m.bbox_max = hi;
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!(diag > 0)) throw input_error(what, "all vertices coincide");
  m.zero_volume_cells = m.negative_cells = 0;
  double edge_sum = 0;
  for (const Cell& c : m.lc) {
    const double v = signed_volume6(m, c);
    m.zero_volume_cells += v == 0;
    m.negative_cells += v < 0;
    if (opt.unit_length <= 0)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          const Vertex &a = m.lv[size_t(c.v[size_t(i)])], &b = m.lv[size_t(c.v[size_t(j)])];
          edge_sum += std::sqrt(double(a.x - b.x) * (a.x - b.x) + double(a.y - b.y) * (a.y - b.y) +
                                double(a.z - b.z) * (a.z - b.z));
        }
  }
  if (opt.unit_length > 0) {
    if (!std::isfinite(opt.unit_length)) throw param_error("unit length must be finite and positive");
    m.unit_length = opt.unit_length;
  } else {
    m.unit_length = edge_sum / (6.0 * double(m.lc.size()));
    if (!(m.unit_length > 0)) m.unit_length = diag / 256;
  }
  build_connectivity(m);
  m.lv.shrink_to_fit();
  m.lc.shrink_to_fit();
  m.preprocess_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vrw::vfray
