#include "reference/vfray/mesh_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "reference/error.h"

namespace vrw::vfray {
namespace {

long long file_size(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) throw input_error(path, "cannot open file");
  if (!S_ISREG(st.st_mode)) throw input_error(path, "not a regular file");
  return st.st_size;
}

bool ends_with(const std::string& s, const std::string& e) {
  if (s.size() < e.size()) return false;
  return std::equal(e.rbegin(), e.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

// ---- .off: streamed tokens ------------------------------------------------

class TokenStream {
 public:
  explicit TokenStream(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "rb")) {
    if (!f_) throw input_error(path, "cannot open file");
    // A file smaller than a chunk gets a buffer of its size (+1 to see the end at once): a
    // zeroed 1 MiB per small file was most of the fuzz target's time per input.
    struct stat st;
    if (fstat(fileno(f_), &st) == 0 && st.st_size >= 0 && size_t(st.st_size) < kChunk) cap_ = size_t(st.st_size) + 1;
    buf_.resize(cap_ + 1);
  }
  ~TokenStream() {
    if (f_) std::fclose(f_);
  }
  // Next whitespace-separated token; empty at end of file. '#' starts a
  // comment to the end of the line. Valid until the next call.
  std::string_view next() {
    for (;;) {
      if (pos_ == end_ && !refill()) return {};
      const char c = buf_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else if (c == '#') {
        while ((pos_ < end_ || refill()) && buf_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
    size_t i = pos_;
    for (;;) {
      while (i < end_ && !std::isspace(static_cast<unsigned char>(buf_[i]))) ++i;
      if (i < end_ || eof_) break;
      // The token runs into the end of the buffer: keep it and read on.
      if (pos_ == 0 && end_ == cap_) throw input_error(path_, "line " + std::to_string(line_) + ": token too long");
      std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
      i -= pos_;
      end_ -= pos_;
      pos_ = 0;
      fill();
    }
    std::string_view t(buf_.data() + pos_, i - pos_);
    pos_ = i;
    return t;
  }
  size_t line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  static constexpr size_t kChunk = size_t(1) << 20;
  bool refill() {
    if (eof_) return false;
    pos_ = end_ = 0;
    fill();
    return end_ > 0;
  }
  void fill() {
    const size_t got = std::fread(buf_.data() + end_, 1, cap_ - end_, f_);
    if (got == 0) {
      if (std::ferror(f_)) throw input_error(path_, "read error");
      eof_ = true;
    }
    end_ += got;
  }
  std::string path_;
  FILE* f_;
  size_t cap_ = kChunk;  // bytes the buffer holds
  std::vector<char> buf_;
  size_t pos_ = 0, end_ = 0, line_ = 1;
  bool eof_ = false;
};

template <typename T>
bool parse_number(std::string_view t, T& out) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

template <typename T>
T expect_number(TokenStream& ts, const char* what) {
  const std::string_view t = ts.next();
  if (t.empty())
    throw input_error(ts.path(),
                      "truncated file: expected " + std::string(what) + " at line " + std::to_string(ts.line()));
  T v;
  if (!parse_number(t, v))
    throw input_error(ts.path(), "line " + std::to_string(ts.line()) + ": expected " + what + ", got '" +
                                     std::string(t.substr(0, 40)) + "'");
  return v;
}

// ---- .vtk: whole file in memory (legacy VTK files of this size class) ------

enum class VtkType { kU8, kI8, kU16, kI16, kU32, kI32, kU64, kI64, kF32, kF64 };

VtkType vtk_type(const std::string& s, const std::string& path) {
  std::string t = s;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (t == "unsigned_char") return VtkType::kU8;
  if (t == "char") return VtkType::kI8;
  if (t == "unsigned_short") return VtkType::kU16;
  if (t == "short") return VtkType::kI16;
  if (t == "unsigned_int") return VtkType::kU32;
  if (t == "int") return VtkType::kI32;
  if (t == "unsigned_long" || t == "vtktypeuint64") return VtkType::kU64;
  if (t == "long" || t == "vtktypeint64" || t == "vtkidtype") return VtkType::kI64;
  if (t == "float") return VtkType::kF32;
  if (t == "double") return VtkType::kF64;
  throw input_error(path, "unsupported VTK data type '" + s + "'");
}
int vtk_size(VtkType t) {
  switch (t) {
    case VtkType::kU8:
    case VtkType::kI8:
      return 1;
    case VtkType::kU16:
    case VtkType::kI16:
      return 2;
    case VtkType::kU32:
    case VtkType::kI32:
    case VtkType::kF32:
      return 4;
    default:
      return 8;
  }
}

class VtkParser {
 public:
  VtkParser(const std::string& path, std::string data) : path_(path), d_(std::move(data)) {}

  std::string line() {  // the rest of the current line, without the newline
    const size_t e = d_.find('\n', pos_);
    std::string s = d_.substr(pos_, e == std::string::npos ? std::string::npos : e - pos_);
    pos_ = e == std::string::npos ? d_.size() : e + 1;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return s;
  }
  std::string token() {  // empty at end of file
    while (pos_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
    const size_t b = pos_;
    while (pos_ < d_.size() && !std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
    return d_.substr(b, pos_ - b);
  }
  std::string expect_token(const char* what) {
    std::string t = token();
    if (t.empty()) fail(std::string("truncated file: expected ") + what);
    return t;
  }
  int64_t expect_int(const char* what) {
    const std::string t = expect_token(what);
    int64_t v;
    if (!parse_number(std::string_view(t), v))
      fail(std::string("expected ") + what + ", got '" + t.substr(0, 40) + "'");
    return v;
  }
  // Binary data starts after the newline ending its keyword line.
  void end_keyword_line() {
    while (pos_ < d_.size() && d_[pos_] != '\n') {
      if (!std::isspace(static_cast<unsigned char>(d_[pos_]))) fail("unexpected text after a keyword line");
      ++pos_;
    }
    if (pos_ < d_.size()) ++pos_;
  }
  // Reads `count` values of `type`, calling f(index, value).
  template <typename F>
  void values(size_t count, VtkType type, bool binary, const char* what, F&& f) {
    values(count, type, binary, true, what, std::forward<F>(f));
  }
  // skip_line = false: the keyword line was already consumed.
  template <typename F>
  void values(size_t count, VtkType type, bool binary, bool skip_line, const char* what, F&& f) {
    if (binary) {
      if (skip_line) end_keyword_line();
      const size_t sz = size_t(vtk_size(type));
      if (count > (d_.size() - pos_) / sz)
        fail(std::string("truncated binary data: ") + what + " needs " + std::to_string(count * sz) + " bytes, " +
             std::to_string(d_.size() - pos_) + " remain");
      const unsigned char* p = reinterpret_cast<const unsigned char*>(d_.data() + pos_);
      for (size_t i = 0; i < count; ++i, p += sz) {
        uint64_t u = 0;
        for (size_t b = 0; b < sz; ++b) u = (u << 8) | p[b];  // big-endian, as legacy VTK writes
        f(i, decode(u, type));
      }
      pos_ += count * sz;
    } else {
      if (count > (d_.size() - pos_) / 2 + 1)
        fail(std::string("truncated data: ") + what + " needs " + std::to_string(count) + " values");
      for (size_t i = 0; i < count; ++i) {
        while (pos_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
        const size_t b = pos_;
        while (pos_ < d_.size() && !std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
        if (b == pos_)
          fail(std::string("truncated data: ") + what + " has " + std::to_string(i) + " of " + std::to_string(count) +
               " values");
        double v;
        std::string_view t(d_.data() + b, pos_ - b);
        if (!parse_number(t, v)) {
          // from_chars has no "nan"/"inf" spelled "-nan": keep the message specific.
          fail(std::string("bad number '") + std::string(t.substr(0, 40)) + "' in " + what);
        }
        f(i, v);
      }
    }
  }
  // Skip "METADATA" blocks (VTK 5 writers): lines up to an empty line.
  void skip_metadata() {
    line();
    for (;;) {
      if (pos_ >= d_.size()) return;
      std::string l = line();
      if (l.find_first_not_of(" \t") == std::string::npos) return;
    }
  }
  // Fails unless `count` values of `type` can still follow: checked before allocating for them, so
  // a header cannot make the reader allocate more than the file holds (ASCII: at least a digit and
  // a separator per value).
  void check_room(size_t count, VtkType type, bool binary, const std::string& what) const {
    const size_t left = d_.size() - pos_, per = binary ? size_t(vtk_size(type)) : 2;
    if (count > left / per + 1)
      fail("truncated data: " + what + " needs " + std::to_string(count) + " values, " + std::to_string(left) +
           " bytes remain");
  }
  size_t pos() const { return pos_; }
  void seek(size_t p) { pos_ = p; }
  [[noreturn]] void fail(const std::string& msg) const {
    throw input_error(path_, msg + " (at byte " + std::to_string(pos_) + ")");
  }

 private:
  static double decode(uint64_t u, VtkType t) {
    switch (t) {
      case VtkType::kU8:
        return double(uint8_t(u));
      case VtkType::kI8:
        return double(int8_t(uint8_t(u)));
      case VtkType::kU16:
        return double(uint16_t(u));
      case VtkType::kI16:
        return double(int16_t(uint16_t(u)));
      case VtkType::kU32:
        return double(uint32_t(u));
      case VtkType::kI32:
        return double(int32_t(uint32_t(u)));
      case VtkType::kU64:
        return double(u);
      case VtkType::kI64:
        return double(int64_t(u));
      case VtkType::kF32: {
        const uint32_t w = uint32_t(u);
        float f;
        std::memcpy(&f, &w, 4);
        return f;
      }
      case VtkType::kF64: {
        double f;
        std::memcpy(&f, &u, 8);
        return f;
      }
    }
    return 0;
  }
  std::string path_;
  std::string d_;
  size_t pos_ = 0;
};

int32_t cell_index(double v, size_t cell, const std::string& path) {
  if (!(v >= 0) || v > double(std::numeric_limits<int32_t>::max()) || v != std::floor(v))
    throw input_error(path, "cell " + std::to_string(cell) + " has a bad vertex index " + std::to_string(v));
  return int32_t(v);
}

// A value read from a file as text for an error line: an integer when it is one, else %g (a huge
// or fractional value must not be converted to int: that overflows and prints garbage).
std::string value_text(double v) {
  if (std::isfinite(v) && std::fabs(v) < 9.0e15 && v == std::floor(v)) return std::to_string(int64_t(v));
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

const char* vtk_cell_name(int t) {
  switch (t) {
    case 1:
      return "vertex";
    case 3:
      return "line";
    case 5:
      return "triangle";
    case 9:
      return "quad";
    case 10:
      return "tetra";
    case 12:
      return "hexahedron";
    case 13:
      return "wedge";
    case 14:
      return "pyramid";
    case 24:
      return "quadratic tetra";
    default:
      return "other";
  }
}

}  // namespace

TetMesh read_off(const std::string& path, const ReadOptions& opt) {
  const long long fsize = file_size(path);
  TokenStream ts(path);
  TetMesh m;
  m.name = path;
  m.scalar_name = "scalar";
  const int64_t nv = expect_number<int64_t>(ts, "the vertex count (header 'nv nt')");
  const int64_t nt = expect_number<int64_t>(ts, "the cell count (header 'nv nt')");
  if (nv < 4 || nt < 1)
    throw input_error(path, "header claims " + std::to_string(nv) + " vertices and " + std::to_string(nt) +
                                " cells; a mesh needs at least 4 and 1");
  // Each vertex line and each cell line takes at least 8 bytes: refuse a
  // header that promises more than the file holds before allocating for it.
  if (nv > (fsize / 8) || nt > (fsize / 8) || nv * 8 + nt * 8 > fsize)
    throw input_error(path, "header claims " + std::to_string(nv) + " vertices and " + std::to_string(nt) +
                                " cells, more than the file's " + std::to_string(fsize) + " bytes can hold");
  if (size_t(nt) > kMaxCells) throw input_error(path, "too many cells (" + std::to_string(nt) + ")");
  m.lv.resize(size_t(nv));
  for (int64_t i = 0; i < nv; ++i) {
    Vertex& p = m.lv[size_t(i)];
    p.x = float(expect_number<double>(ts, "a vertex x"));
    p.y = float(expect_number<double>(ts, "a vertex y"));
    p.z = float(expect_number<double>(ts, "a vertex z"));
    p.s = float(expect_number<double>(ts, "a vertex scalar"));
  }
  m.lc.resize(size_t(nt));
  for (int64_t c = 0; c < nt; ++c) {
    for (int k = 0; k < 4; ++k) {
      const int64_t v = expect_number<int64_t>(ts, "a cell vertex index");
      if (v < 0 || v >= nv)
        throw input_error(path, "line " + std::to_string(ts.line()) + ": cell " + std::to_string(c) +
                                    " has vertex index " + std::to_string(v) + " out of range [0, " +
                                    std::to_string(nv - 1) + "]");
      m.lc[size_t(c)].v[size_t(k)] = int32_t(v);
    }
    m.lc[size_t(c)].n = {-1, -1, -1, -1};
  }
  const std::string_view extra = ts.next();
  if (!extra.empty())
    throw input_error(path, "line " + std::to_string(ts.line()) + ": unexpected '" + std::string(extra.substr(0, 40)) +
                                "' after the last of " + std::to_string(nt) + " cells");
  finish_mesh(m, opt.mesh);
  return m;
}

TetMesh read_vtk(const std::string& path, const ReadOptions& opt) {
  file_size(path);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw input_error(path, "cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  VtkParser p(path, ss.str());
  const std::string magic = p.line();
  const std::string tag = "# vtk DataFile Version ";
  if (magic.compare(0, tag.size(), tag) != 0)
    p.fail("not a legacy VTK file (first line must start with '" + tag + "')");
  const int major = std::atoi(magic.c_str() + tag.size());
  p.line();  // title
  std::string fmt = p.line();
  fmt.erase(fmt.find_last_not_of(" \t") + 1);
  const bool binary = fmt == "BINARY";
  if (!binary && fmt != "ASCII") p.fail("third line must be ASCII or BINARY, got '" + fmt.substr(0, 40) + "'");

  TetMesh m;
  m.name = path;
  int64_t npoints = -1, ncells = -1;
  bool have_types = false;
  enum Section { kNone, kPoint, kCell } section = kNone;
  int64_t section_n = 0;
  // Point arrays kept: the one asked for by name, else the first
  // one-component array, else the first array of any shape (its magnitude).
  struct Kept {
    std::vector<double> v;
    std::string name;
  } named, first_scalar, first_any;
  std::vector<std::string> names;
  auto read_array = [&](const std::string& name, int64_t ncomp, int64_t ntuples, VtkType type, bool skip_line = true) {
    if (ncomp < 1 || ncomp > 64 || ntuples < 0) p.fail("bad array shape for '" + name + "'");
    if (section == kPoint && ntuples != npoints)
      p.fail("point array '" + name + "' has " + std::to_string(ntuples) + " tuples for " + std::to_string(npoints) +
             " points");
    Kept* keep = nullptr;
    if (section == kPoint) {
      names.push_back(name);
      if (!opt.scalar.empty()) {
        if (name == opt.scalar && named.name.empty()) keep = &named;
      } else if (ncomp == 1 && first_scalar.name.empty()) {
        keep = &first_scalar;
      } else if (first_any.name.empty()) {
        keep = &first_any;
      }
    }
    p.check_room(size_t(ncomp * ntuples), type, binary, "array '" + name + "'");
    if (keep) keep->v.assign(size_t(ntuples), 0.0);
    p.values(size_t(ncomp * ntuples), type, binary, skip_line, name.c_str(), [&](size_t i, double v) {
      if (!keep) return;
      if (ncomp == 1)
        keep->v[i] = v;
      else
        keep->v[i / size_t(ncomp)] += v * v;
    });
    if (keep) {
      if (ncomp > 1)
        for (double& v : keep->v) v = std::sqrt(v);
      keep->name = name + (ncomp > 1 ? " (magnitude)" : "");
    }
  };
  for (;;) {
    std::string kw = p.token();
    if (kw.empty()) break;
    std::transform(kw.begin(), kw.end(), kw.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    if (kw == "DATASET") {
      const std::string t = p.expect_token("a dataset type");
      if (t != "UNSTRUCTURED_GRID") p.fail("dataset type " + t + " is not supported (need UNSTRUCTURED_GRID)");
    } else if (kw == "POINTS") {
      npoints = p.expect_int("the point count");
      const VtkType t = vtk_type(p.expect_token("a point type"), path);
      if (npoints < 4 || npoints > std::numeric_limits<int32_t>::max())
        p.fail("bad point count " + std::to_string(npoints));
      if (size_t(npoints) > p.pos() + (size_t(1) << 40)) p.fail("bad point count");
      p.check_room(size_t(npoints) * 3, t, binary, "POINTS");
      m.lv.assign(size_t(npoints), Vertex{0, 0, 0, 0});
      p.values(size_t(npoints) * 3, t, binary, "POINTS", [&](size_t i, double v) {
        float* q = &m.lv[i / 3].x;
        q[i % 3] = float(v);
      });
    } else if (kw == "CELLS") {
      const int64_t a = p.expect_int("the cell count"), b = p.expect_int("the cell list size");
      if (a < 0 || b < 0) p.fail("bad CELLS header");
      if (major >= 5) {
        // OFFSETS then CONNECTIVITY arrays.
        ncells = a - 1;
        if (ncells < 1 || size_t(ncells) > kMaxCells) p.fail("bad cell count " + std::to_string(ncells));
        if (b != 4 * ncells)
          p.fail("only linear tetrahedra are supported (connectivity size " + std::to_string(b) + " for " +
                 std::to_string(ncells) + " cells)");
        if (p.expect_token("OFFSETS") != "OFFSETS") p.fail("expected OFFSETS");
        VtkType t = vtk_type(p.expect_token("an offsets type"), path);
        p.values(size_t(a), t, binary, "OFFSETS", [&](size_t i, double v) {
          if (v != double(4 * int64_t(i)))
            p.fail("cell " + std::to_string(i == 0 ? 0 : i - 1) +
                   " does not have 4 points; only linear tetrahedra are supported");
        });
        if (p.expect_token("CONNECTIVITY") != "CONNECTIVITY") p.fail("expected CONNECTIVITY");
        t = vtk_type(p.expect_token("a connectivity type"), path);
        p.check_room(size_t(b), t, binary, "CONNECTIVITY");
        m.lc.assign(size_t(ncells), Cell{{0, 0, 0, 0}, {-1, -1, -1, -1}});
        p.values(size_t(b), t, binary, "CONNECTIVITY",
                 [&](size_t i, double v) { m.lc[i / 4].v[i % 4] = cell_index(v, i / 4, path); });
      } else {
        ncells = a;
        if (ncells < 1 || size_t(ncells) > kMaxCells) p.fail("bad cell count " + std::to_string(ncells));
        if (b != 5 * ncells)
          p.fail("only linear tetrahedra are supported (cell list size " + std::to_string(b) + " is not 5 per cell)");
        p.check_room(size_t(b), VtkType::kI32, binary, "CELLS");
        m.lc.assign(size_t(ncells), Cell{{0, 0, 0, 0}, {-1, -1, -1, -1}});
        p.values(size_t(b), VtkType::kI32, binary, "CELLS", [&](size_t i, double v) {
          const size_t c = i / 5, k = i % 5;
          if (k == 0) {
            if (v != 4)
              p.fail("cell " + std::to_string(c) + " has " + value_text(v) +
                     " points; only linear tetrahedra are supported");
          } else {
            m.lc[c].v[k - 1] = cell_index(v, c, path);
          }
        });
      }
    } else if (kw == "CELL_TYPES") {
      const int64_t n = p.expect_int("the cell-type count");
      if (n != ncells)
        p.fail("CELL_TYPES has " + std::to_string(n) + " entries for " + std::to_string(ncells) + " cells");
      p.values(size_t(n), VtkType::kI32, binary, "CELL_TYPES", [&](size_t i, double v) {
        if (v != 10)
          p.fail("cell " + std::to_string(i) + " has VTK type " + value_text(v) + " (" +
                 (v >= 0 && v <= 100 && v == std::floor(v) ? vtk_cell_name(int(v)) : "not a VTK cell type") +
                 "); only linear tetrahedra (type 10) are supported");
      });
      have_types = true;
    } else if (kw == "POINT_DATA" || kw == "CELL_DATA") {
      section_n = p.expect_int("a data count");
      section = kw == "POINT_DATA" ? kPoint : kCell;
      if (section == kPoint && section_n != npoints)
        p.fail("POINT_DATA count " + std::to_string(section_n) + " differs from the " + std::to_string(npoints) +
               " points");
      if (section == kCell && section_n != ncells) p.fail("CELL_DATA count differs from the cell count");
    } else if (kw == "FIELD") {
      p.expect_token("a field name");
      const int64_t k = p.expect_int("the field's array count");
      if (k < 0 || k > 4096) p.fail("bad FIELD array count");
      for (int64_t i = 0; i < k; ++i) {
        std::string name = p.expect_token("an array name");
        if (name == "METADATA") {
          p.skip_metadata();
          name = p.expect_token("an array name");
        }
        const int64_t nc = p.expect_int("a component count"), nt = p.expect_int("a tuple count");
        const VtkType t = vtk_type(p.expect_token("an array type"), path);
        if (section == kNone) {  // dataset-level field data: not per point
          if (nc < 0 || nt < 0 || nc * nt > int64_t(1) << 32) p.fail("bad field array shape");
          p.values(size_t(nc * nt), t, binary, name.c_str(), [](size_t, double) {});
        } else {
          read_array(name, nc, nt, t);
        }
      }
    } else if (kw == "SCALARS") {
      const std::string name = p.expect_token("a scalar name");
      const VtkType t = vtk_type(p.expect_token("a scalar type"), path);
      // An optional component count on the same line, then (normally) a
      // LOOKUP_TABLE line; binary data starts after whichever line is last.
      std::string rest = p.line();
      int64_t nc = 1;
      {
        std::stringstream ls(rest);
        std::string tok;
        if (ls >> tok) {
          if (!parse_number(std::string_view(tok), nc))
            p.fail("bad component count '" + tok.substr(0, 40) + "' for '" + name + "'");
        }
      }
      const size_t save = p.pos();
      bool table = p.token() == "LOOKUP_TABLE";
      if (table)
        p.token();
      else
        p.seek(save);
      read_array(name, nc, section_n, t, table);
    } else if (kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS" || kw == "TENSORS6") {
      const std::string name = p.expect_token("an array name");
      const VtkType t = vtk_type(p.expect_token("an array type"), path);
      read_array(name, kw == "TENSORS" ? 9 : kw == "TENSORS6" ? 6 : 3, section_n, t);
    } else if (kw == "TEXTURE_COORDINATES") {
      const std::string name = p.expect_token("an array name");
      const int64_t dim = p.expect_int("a dimension");
      const VtkType t = vtk_type(p.expect_token("an array type"), path);
      read_array(name, dim, section_n, t);
    } else if (kw == "GLOBAL_IDS" || kw == "PEDIGREE_IDS") {
      const std::string name = p.expect_token("an array name");
      const VtkType t = vtk_type(p.expect_token("an array type"), path);
      read_array(name, 1, section_n, t);
    } else if (kw == "COLOR_SCALARS") {
      const std::string name = p.expect_token("an array name");
      const int64_t nc = p.expect_int("a component count");
      read_array(name, nc, section_n, binary ? VtkType::kU8 : VtkType::kF32);
    } else if (kw == "LOOKUP_TABLE") {
      p.expect_token("a table name");
      const int64_t n = p.expect_int("a table size");
      if (n < 0 || n > (int64_t(1) << 24)) p.fail("bad LOOKUP_TABLE size");
      p.values(size_t(4 * n), binary ? VtkType::kU8 : VtkType::kF32, binary, "LOOKUP_TABLE", [](size_t, double) {});
    } else if (kw == "METADATA") {
      p.skip_metadata();
    } else {
      p.fail("unexpected keyword '" + kw.substr(0, 40) + "'");
    }
  }
  if (npoints < 0) throw input_error(path, "no POINTS");
  if (ncells < 0) throw input_error(path, "no CELLS");
  if (!have_types) throw input_error(path, "no CELL_TYPES (cannot check the cells are tetrahedra)");
  Kept& chosen = !opt.scalar.empty() ? named : !first_scalar.name.empty() ? first_scalar : first_any;
  if (chosen.name.empty()) {
    if (!opt.scalar.empty()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw input_error(path, "no point array named '" + opt.scalar + "'" +
                                  (list.empty() ? " (the file has no point data)" : " (have: " + list + ")"));
    }
    throw input_error(path, "no point data: a point scalar is needed");
  }
  for (size_t i = 0; i < size_t(npoints); ++i) m.lv[i].s = float(chosen.v[i]);
  m.scalar_name = chosen.name;
  named = first_scalar = first_any = Kept{};
  finish_mesh(m, opt.mesh);
  return m;
}

bool is_mesh_file(const std::string& path) { return ends_with(path, ".off") || ends_with(path, ".vtk"); }

TetMesh read_mesh(const std::string& path, const ReadOptions& opt) {
  if (ends_with(path, ".off")) return read_off(path, opt);
  if (ends_with(path, ".vtk")) return read_vtk(path, opt);
  throw input_error(path, "unknown mesh format (expected .off or .vtk)");
}

TetMesh tetrahedralize(const Volume& vol, int per_cube) {
  if (per_cube != 5 && per_cube != 6) throw param_error("tetrahedra per cube must be 5 or 6");
  const int nx = vol.dims[0], ny = vol.dims[1], nz = vol.dims[2];
  if (nx < 2 || ny < 2 || nz < 2)
    throw param_error("a volume needs at least 2 voxels per axis to split into tetrahedra");
  const size_t cubes = size_t(nx - 1) * (ny - 1) * (nz - 1);
  if (cubes * size_t(per_cube) > kMaxCells) throw param_error("volume too large to split into tetrahedra");
  TetMesh m;
  m.name = vol.name.empty() ? "volume" : vol.name;
  m.name += " split " + std::to_string(per_cube) + " per cube";
  m.scalar_name = "voxel";
  m.lv.resize(vol.voxel_count());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const size_t id = vol.index(i, j, k);
        m.lv[id] = {float(i * vol.spacing[0]), float(j * vol.spacing[1]), float(k * vol.spacing[2]),
                    float(vol.data[id] / 65535.0)};
      }
  // Cube corners by bit: x = 1, y = 2, z = 4.
  // Five: four corner cells around a central one; the central cell uses the
  // corners of one parity (1,2,4,7 or 0,3,5,6), alternating cube by cube so
  // that both cubes sharing a face cut it along the same diagonal.
  static const int kFive[2][5][4] = {{{0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}, {1, 2, 4, 7}},
                                     {{1, 0, 3, 5}, {2, 0, 3, 6}, {4, 0, 5, 6}, {7, 3, 5, 6}, {0, 3, 5, 6}}};
  // Six (Kuhn): one cell per axis order, each a path 0 -> 7 along the edges.
  static const int kSix[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  m.lc.reserve(cubes * size_t(per_cube));
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        int32_t corner[8];
        for (int c = 0; c < 8; ++c) corner[c] = int32_t(vol.index(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)));
        const int parity = (i + j + k) & 1;
        for (int t = 0; t < per_cube; ++t) {
          const int* q = per_cube == 5 ? kFive[parity][t] : kSix[t];
          Cell c{{corner[q[0]], corner[q[1]], corner[q[2]], corner[q[3]]}, {-1, -1, -1, -1}};
          if (signed_volume6(m, c) < 0) std::swap(c.v[2], c.v[3]);  // orient positively
          m.lc.push_back(c);
        }
      }
  MeshOptions mo;
  mo.window_given = true;
  mo.window_lo = vol.window_lo;
  mo.window_hi = vol.window_hi;
  mo.scalars_normalised = true;
  mo.unit_length = std::min({vol.spacing[0], vol.spacing[1], vol.spacing[2]});
  finish_mesh(m, mo);
  return m;
}

}  // namespace vrw::vfray
