// Writes the seed corpus of every fuzz target from the real datasets: headers as the data
// folder has them (sizes cut down) with a small crop of their data, in each encoding and
// framing the targets take, and a few whole small meshes. Nothing is copied into the repository:
// the seeds go to <out>/<target>/ in the build tree. The hand-written seeds (the bad-input
// tests' files and the corpus) are committed in tests/fuzz/seeds/<target>/.
//
//   fuzz_make_seeds <data dir> <out dir>
#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p, size_t max = SIZE_MAX) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  std::string s;
  s.resize(max == SIZE_MAX ? size_t(fs::file_size(p)) : std::min<size_t>(max, size_t(fs::file_size(p))));
  f.read(s.data(), std::streamsize(s.size()));
  s.resize(size_t(f.gcount()));
  return s;
}

void put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream f(dir / name, std::ios::binary);
  f << bytes;
}

std::string gzip(const std::string& in) {
  z_stream zs{};
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("zlib");
  std::string out(deflateBound(&zs, uLong(in.size())) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  zs.avail_in = uInt(in.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  if (deflate(&zs, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("zlib deflate");
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

// The first `n` decompressed bytes of a gzip file.
std::string gunzip_head(const fs::path& p, size_t n) {
  gzFile g = gzopen(p.string().c_str(), "rb");
  if (!g) throw std::runtime_error("cannot open " + p.string());
  std::string s(n, '\0');
  const int got = gzread(g, s.data(), unsigned(n));
  gzclose(g);
  s.resize(got > 0 ? size_t(got) : 0);
  return s;
}

// A header's lines, with "sizes:" replaced and "data file:"/"encoding:" dropped (the caller
// appends its own).
std::string header_body(const std::string& hdr, const std::string& sizes) {
  std::istringstream in(hdr);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.empty()) break;
    if (line.rfind("sizes:", 0) == 0)
      out += "sizes: " + sizes + "\n";
    else if (line.rfind("data file:", 0) == 0 || line.rfind("encoding:", 0) == 0)
      continue;
    else
      out += line + "\n";
  }
  return out;
}

std::string as_text(const std::string& data, int type_size, bool hex) {
  std::string out;
  char buf[32];
  for (size_t i = 0; i + size_t(type_size) <= data.size(); i += size_t(type_size)) {
    if (hex) {
      for (int b = 0; b < type_size; ++b) {
        std::snprintf(buf, sizeof buf, "%02x", unsigned(uint8_t(data[i + size_t(b)])));
        out += buf;
      }
      if ((i / size_t(type_size)) % 16 == 15) out += "\n";
    } else {
      long long v = 0;
      if (type_size == 1) v = uint8_t(data[i]);
      if (type_size == 2) v = int16_t(uint16_t(uint8_t(data[i])) | uint16_t(uint8_t(data[i + 1])) << 8);
      if (type_size == 4) {
        float f;
        std::memcpy(&f, data.data() + i, 4);
        std::snprintf(buf, sizeof buf, "%g ", double(f));
        out += buf;
        continue;
      }
      out += std::to_string(v) + " ";
    }
  }
  return out + "\n";
}

struct RegularSeed {
  std::string header;  // the dataset's own header
  std::string data;    // a crop of its decoded data (x fastest, the first rows)
  std::string sizes;   // sizes that match the crop
  int type_size;
  std::string name;
};

// Meshes: the tetraMesh.vtk points, cells and point scalars, read from its ASCII text.
struct SmallMesh {
  std::vector<float> pts;
  std::vector<int> cells;  // 4 per cell
  std::vector<float> scalars;
};

SmallMesh read_ascii_vtk(const std::string& text) {
  SmallMesh m;
  std::istringstream in(text);
  std::string w;
  while (in >> w) {
    if (w == "POINTS") {
      size_t n;
      in >> n >> w;
      m.pts.resize(3 * n);
      for (float& v : m.pts) in >> v;
    } else if (w == "CELLS") {
      size_t n, len;
      in >> n >> len;
      for (size_t c = 0; c < n; ++c) {
        int k;
        in >> k;
        for (int j = 0; j < k; ++j) {
          int v;
          in >> v;
          m.cells.push_back(v);
        }
      }
    } else if (w == "LOOKUP_TABLE") {
      in >> w;
      m.scalars.resize(m.pts.size() / 3);
      for (float& v : m.scalars) in >> v;
    }
  }
  return m;
}

void be32(std::string& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out += char((v >> s) & 0xff);
}

std::string binary_vtk(const SmallMesh& m, bool version5) {
  const size_t np = m.pts.size() / 3, nc = m.cells.size() / 4;
  std::string o = std::string("# vtk DataFile Version ") + (version5 ? "5.1" : "3.0") +
                  "\nseed\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS " + std::to_string(np) + " float\n";
  for (float f : m.pts) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    be32(o, u);
  }
  if (version5) {
    o += "\nCELLS " + std::to_string(nc + 1) + " " + std::to_string(4 * nc) + "\nOFFSETS vtktypeint64\n";
    for (size_t c = 0; c <= nc; ++c) {
      be32(o, 0);
      be32(o, uint32_t(4 * c));
    }
    o += "\nCONNECTIVITY vtktypeint64\n";
    for (int v : m.cells) {
      be32(o, 0);
      be32(o, uint32_t(v));
    }
  } else {
    o += "\nCELLS " + std::to_string(nc) + " " + std::to_string(5 * nc) + "\n";
    for (size_t c = 0; c < nc; ++c) {
      be32(o, 4);
      for (int j = 0; j < 4; ++j) be32(o, uint32_t(m.cells[4 * c + size_t(j)]));
    }
  }
  o += "\nCELL_TYPES " + std::to_string(nc) + "\n";
  for (size_t c = 0; c < nc; ++c) be32(o, 10);
  o += "\nPOINT_DATA " + std::to_string(np) + "\nSCALARS value float 1\nLOOKUP_TABLE default\n";
  for (float f : m.scalars) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    be32(o, u);
  }
  return o + "\n";
}

std::string ascii_vtk5(const SmallMesh& m) {
  const size_t np = m.pts.size() / 3, nc = m.cells.size() / 4;
  std::ostringstream o;
  o << "# vtk DataFile Version 5.1\nseed\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " << np << " float\n";
  for (size_t i = 0; i < m.pts.size(); ++i) o << m.pts[i] << (i % 3 == 2 ? "\n" : " ");
  o << "CELLS " << nc + 1 << " " << 4 * nc << "\nOFFSETS vtktypeint64\n";
  for (size_t c = 0; c <= nc; ++c) o << 4 * c << " ";
  o << "\nCONNECTIVITY vtktypeint64\n";
  for (int v : m.cells) o << v << " ";
  o << "\nCELL_TYPES " << nc << "\n";
  for (size_t c = 0; c < nc; ++c) o << "10 ";
  o << "\nPOINT_DATA " << np << "\nFIELD FieldData 1\nvalue 1 " << np << " float\n";
  for (float f : m.scalars) o << f << " ";
  o << "\n";
  return o.str();
}

// The first `ncells` cells of an .off file and the vertices they use, renumbered.
std::string off_crop(const fs::path& p, size_t ncells) {
  std::ifstream in(p);
  long long n, t;
  in >> n >> t;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> verts{size_t(n)};
  for (auto& v : verts) std::getline(in, v);
  std::vector<long long> used(size_t(n), -1);
  std::vector<std::string> kept;
  std::ostringstream cells;
  for (size_t c = 0; c < ncells && c < size_t(t); ++c) {
    for (int k = 0; k < 4; ++k) {
      long long v;
      in >> v;
      if (used[size_t(v)] < 0) {
        used[size_t(v)] = (long long)kept.size();
        kept.push_back(verts[size_t(v)]);
      }
      cells << used[size_t(v)] << (k == 3 ? "\n" : " ");
    }
  }
  std::string o = std::to_string(kept.size()) + " " + std::to_string(std::min<long long>(t, (long long)ncells)) + "\n";
  for (const auto& v : kept) o += v + "\n";
  return o + cells.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <data dir> <out dir>\n", argv[0]);
    return 2;
  }
  const fs::path data(argv[1]), out(argv[2]);
  const fs::path reg = data / "regular", tet = data / "tetra";
  try {
    std::vector<RegularSeed> vols;
    // 16x4x2 (x fastest: the first rows of the first slices) of each regular dataset.
    vols.push_back({slurp(reg / "neghip_64x64x64_uint8.nhdr"),
                    slurp(reg / "neghip_64x64x64_uint8.raw", 64 * 64 * 33).substr(64 * 64 * 32 + 64 * 28, 64 * 8),
                    "64 8 1", 1, "neghip"});
    vols.push_back({slurp(reg / "headsq_64x64x93_int16le.nhdr"),
                    slurp(reg / "headsq_64x64x93_int16le.raw", 64 * 64 * 2 * 47)
                        .substr(64 * 64 * 2 * 46 + 64 * 2 * 28, 64 * 8 * 2),
                    "64 8 1", 2, "headsq"});
    vols.push_back({slurp(reg / "hydrogen_64x64x64_float32le.nhdr"),
                    slurp(reg / "hydrogen_64x64x64_float32le.raw", 64 * 64 * 4 * 4).substr(64 * 30 * 4, 64 * 4 * 4),
                    "64 4 1", 4, "hydrogen"});
    vols.push_back(
        {slurp(reg / "engine_256x256x128_uint8.nhdr"),
         gunzip_head(reg / "engine_256x256x128_uint8.raw.gz", 256 * 256 * 64).substr(256 * 256 * 63, 256 * 8),
         "256 8 1", 1, "engine"});
    vols.push_back({slurp(reg / "bonsai_256x256x256_uint8.nhdr"),
                    slurp(reg / "bonsai_256x256x256_uint8.raw", 256 * 256 * 128).substr(256 * 256 * 127, 256 * 4),
                    "256 4 1", 1, "bonsai"});
    {
      // tooth.nrrd is attached: its header up to the blank line, then raw data.
      const std::string t = slurp(reg / "tooth.nrrd", 1 << 16);
      const size_t end = t.find("\n\n");
      vols.push_back({t.substr(0, end + 1), t.substr(end + 2 + 103 * 40, 103 * 4), "103 4 1", 1, "tooth"});
    }
    for (const RegularSeed& v : vols) {
      const std::string body = header_body(v.header, v.sizes);
      const std::string hs = v.type_size > 1 && body.find("endian") == std::string::npos ? "endian: little\n" : "";
      // Attached, in each encoding.
      put(out / "nrrd_attached", v.name + "_raw.nrrd", body + hs + "encoding: raw\n\n" + v.data);
      put(out / "nrrd_attached", v.name + "_gzip.nrrd", body + hs + "encoding: gzip\n\n" + gzip(v.data));
      put(out / "nrrd_attached", v.name + "_ascii.nrrd",
          body + "encoding: ascii\n\n" + as_text(v.data, v.type_size, false));
      put(out / "nrrd_attached", v.name + "_hex.nrrd", body + hs + "encoding: hex\n\n" + as_text(v.data, 1, true));
      // Detached: header, NUL, data file d.raw.
      put(out / "nrrd_detached", v.name + "_raw",
          body + hs + "encoding: raw\ndata file: d.raw\n" + std::string(1, '\0') + v.data);
      put(out / "nrrd_detached", v.name + "_gzip",
          body + hs + "encoding: gzip\ndata file: d.raw\n" + std::string(1, '\0') + gzip(v.data));
      // Raw with layout options: one token per line, NUL, the file.
      std::istringstream sz(v.sizes);
      int nx, ny, nz;
      sz >> nx >> ny >> nz;
      const std::string dims =
          "--raw-dims\n" + std::to_string(nx) + "," + std::to_string(ny) + "," + std::to_string(nz);
      const char* type = v.type_size == 1 ? "uint8" : v.type_size == 2 ? "int16" : "float32";
      put(out / "raw_layout", v.name, dims + "\n--raw-type\n" + type + "\n" + std::string(1, '\0') + v.data);
      put(out / "raw_layout", v.name + "_header",
          dims + "\n--raw-type\n" + type + "\n--raw-header-bytes\n16\n--spacing\n3.2,3.2,1.5\n" + std::string(1, '\0') +
              std::string(16, 'H') + v.data);
      put(out / "raw_layout", v.name + "_window",
          dims + "\n--raw-type\n" + type + "\n--big-endian\n--window\n10:200\n" + std::string(1, '\0') + v.data);
    }
    put(out / "off", "bluntfin.off", off_crop(tet / "bluntfin_q0density.off", 40));
    put(out / "off", "post.off", off_crop(tet / "post_q4energy.off", 40));
    const std::string tm = slurp(tet / "tetraMesh.vtk");
    const SmallMesh m = read_ascii_vtk(tm);
    put(out / "vtk", "tetraMesh.vtk", tm);
    put(out / "vtk", "tetraMesh_binary3.vtk", binary_vtk(m, false));
    put(out / "vtk", "tetraMesh_binary5.vtk", binary_vtk(m, true));
    put(out / "vtk", "tetraMesh_ascii5.vtk", ascii_vtk5(m));
    // The real binary files' headers and FIELD data (cut: the parser's way into them).
    put(out / "vtk", "post_head.vtk", slurp(tet / "post.vtk", 2048));
    put(out / "vtk", "cylinder_head.vtk", slurp(tet / "CylinderLinear.vtk", 2048));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
