#include "reference/volume_io.h"

#include <teem/nrrd.h>
#include <zlib.h>

#include <sys/stat.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include "reference/error.h"
#include "reference/generators.h"

namespace vrw {
namespace {

bool host_is_little() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

void swap_bytes(void* data, size_t count, int size) {
  auto* p = static_cast<uint8_t*>(data);
  for (size_t i = 0; i < count; ++i, p += size) std::reverse(p, p + size);
}

// The directory part of a path ("" for a bare name), with its trailing slash.
std::string dir_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

// Inflates the gzip stream that starts `offset` bytes into `file` without keeping it, to check
// it before anything is allocated: its decompressed length (counted up to `limit` + 1 bytes, so
// a small file that claims a huge size costs nothing), whether it ended properly, and whether
// bytes follow its end.
struct GzipInfo {
  uint64_t out_bytes = 0;
  bool complete = false;
  uint64_t trailing = 0;
};
GzipInfo inspect_gzip(const std::string& file, uint64_t offset, uint64_t limit) {
  GzipInfo g;
  std::ifstream f(file, std::ios::binary);
  if (!f) return g;
  f.seekg(std::streamoff(offset));
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 16) != Z_OK) return g;
  std::vector<unsigned char> in(1 << 16), out(1 << 16);
  int ret = Z_OK;
  while (ret != Z_STREAM_END && g.out_bytes <= limit) {
    if (zs.avail_in == 0) {
      f.read(reinterpret_cast<char*>(in.data()), std::streamsize(in.size()));
      zs.avail_in = uInt(f.gcount());
      zs.next_in = in.data();
      if (zs.avail_in == 0) break;  // the file ended before the stream
    }
    zs.avail_out = uInt(out.size());
    zs.next_out = out.data();
    ret = inflate(&zs, Z_NO_FLUSH);
    g.out_bytes += out.size() - zs.avail_out;
    if (ret != Z_OK && ret != Z_STREAM_END) break;
  }
  g.complete = ret == Z_STREAM_END;
  if (g.complete) {
    g.trailing = zs.avail_in;
    char c;
    while (f.get(c)) ++g.trailing;
  }
  inflateEnd(&zs);
  return g;
}

// What teem is not asked to judge, checked on the header as teem's airOneLine reads it (lines end
// at "\n", "\r\n" or a lone "\r"; an attached header ends at the first empty line).
//  - Only NRRD itself: nrrdLoad would also read PNM, PNG, VTK and plain-text files given a .nrrd
//    name (and its text reader leaks when the numbers do not parse).
//  - Lines of sane length: teem formats a field line it cannot parse into a fixed buffer on its
//    stack, which overflows from about 900 bytes on; real header lines are a few dozen bytes.
//  - The field order the format requires: teem leaks its parse state (and says only "don't yet
//    have a valid dimension") when a per-axis field comes before "dimension", or a space field
//    before "space"/"space dimension". Field names as teem matches them: case and spaces do not
//    count.
//  - One data file: teem's LIST reader overruns its line buffer when the list ends without a
//    newline, and neither a list nor a file-name pattern would get the size checks.
// Returns where an attached header's data begins (the byte after the empty line), -1 if no empty
// line ends the header.
constexpr size_t kMaxHeaderLine = 512;
int64_t check_nrrd_header(const std::string& path) {
  static const char* const kPerAxis[] = {"sizes",    "spacings", "thicknesses",    "axismins",
                                         "axismaxs", "centers",  "centerings",     "labels",
                                         "units",    "kinds",    "spacedirections"};
  static const char* const kPerSpace[] = {"spaceunits", "spaceorigin", "measurementframe", "spacedirections"};
  std::ifstream f(path, std::ios::binary);
  std::streambuf* in = f.rdbuf();
  bool have_dim = false, have_space = false;
  int64_t pos = 0;
  size_t n = 0;
  std::string line;
  for (int c = in->sbumpc();; c = in->sbumpc()) {
    if (c != EOF && c != '\n' && c != '\r') {
      ++pos;
      line += char(c);
      if (line.size() > kMaxHeaderLine && line[0] != '#')
        throw input_error(path, "bad NRRD header: line " + std::to_string(n + 1) + " is longer than " +
                                    std::to_string(kMaxHeaderLine) + " bytes");
      continue;
    }
    if (c == EOF && line.empty()) return -1;
    if (c != EOF) ++pos;
    if (c == '\r' && in->sgetc() == '\n') {
      in->sbumpc();
      ++pos;
    }
    ++n;
    if (n == 1) {
      if (line.size() != 8 || line.compare(0, 7, "NRRD000") != 0 || line[7] < '1' || line[7] > '5')
        throw input_error(path, "not a NRRD file (its first line must be NRRD0001 to NRRD0005)");
    } else if (line.empty()) {
      return pos;
    } else if (line[0] != '#') {
      const size_t colon = line.find(':');
      if (colon != std::string::npos && line.compare(colon, 2, ":=") != 0) {  // else: key:=value, or teem says
        std::string field;
        for (char ch : line.substr(0, colon))
          if (ch != ' ') field += char(std::tolower(static_cast<unsigned char>(ch)));
        if (field == "datafile") {
          std::string value = line.substr(colon + 1);
          value.erase(0, value.find_first_not_of(" \t"));
          // SKIPLIST too: teem's reader leaks its list of names when a SKIPLIST header fails (fuzz).
          if (value.rfind("LIST", 0) == 0 || value.rfind("SKIPLIST", 0) == 0 || value.find('%') != std::string::npos)
            throw input_error(path, "bad NRRD header: data file '" + value.substr(0, 40) +
                                        "': vrw reads one data file (no LIST, SKIPLIST or file-name pattern)");
        }
        if (field == "dimension") have_dim = true;
        if (field == "space" || field == "spacedimension") have_space = true;
        for (const char* a : kPerAxis)
          if (field == a && !have_dim)
            throw input_error(path, "bad NRRD header: field '" + line.substr(0, colon) + "' comes before 'dimension'");
        for (const char* a : kPerSpace)
          if (field == a && !have_space)
            throw input_error(path, "bad NRRD header: field '" + line.substr(0, colon) +
                                        "' comes before 'space' or 'space dimension'");
      }
    }
    if (c == EOF) return -1;
    line.clear();
  }
}

template <typename T>
std::array<double, 2> min_max(const T* p, size_t n) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = 0; i < n; ++i) {
    double v = double(p[i]);
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) lo = hi = 0;
  return {lo, hi};
}

int64_t file_size(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return -1;
  if (!S_ISREG(st.st_mode)) return -2;
  return int64_t(st.st_size);
}

std::string biff_message() {
  char* err = biffGetDone(NRRD);
  std::string s = err ? err : "unknown teem error";
  free(err);
  // teem's messages span lines; keep the most specific one (the last non-empty).
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < s.size()) {
    size_t end = s.find('\n', start);
    if (end == std::string::npos) end = s.size();
    std::string line = s.substr(start, end - start);
    if (line.find_first_not_of(" \t") != std::string::npos) lines.push_back(line);
    start = end + 1;
  }
  if (lines.empty()) return s;
  std::string last = lines.back();
  size_t colon = last.find("] ");
  if (colon != std::string::npos) last = last.substr(colon + 2);
  while (!last.empty() && last.front() == ' ') last.erase(last.begin());
  return last;
}

// The header's space and space directions in words (Volume::orientation).
std::string orientation_of(const Nrrd& hdr) {
  if (hdr.spaceDim == 0) return "";
  std::string s;
  if (hdr.space != nrrdSpaceUnknown) s = std::string("space ") + airEnumStr(nrrdSpace, hdr.space) + ", ";
  s += "directions";
  for (unsigned a = 0; a < 3 && a < hdr.dim; ++a) {
    s += " (";
    for (unsigned c = 0; c < hdr.spaceDim; ++c) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%g", c ? "," : "", hdr.axis[a].spaceDirection[c]);
      s += b;
    }
    s += ")";
  }
  return s;
}

}  // namespace

void convert_native(Volume& v, const void* src, VoxelType type, const LoadOptions& opt) {
  const size_t n = v.voxel_count();
  v.source_type = type;
  std::array<double, 2> w{};
  switch (type) {
    case VoxelType::kUInt8:
      w = {0, 255};
      break;
    case VoxelType::kUInt16:
      w = {0, 65535};
      break;
    case VoxelType::kInt16:
      w = {-32768, 32767};
      break;
    case VoxelType::kFloat32:
      w = min_max(static_cast<const float*>(src), n);
      break;
  }
  if (opt.window) {
    w = *opt.window;
    if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !(w[0] < w[1]))
      throw param_error("window must be lo:hi with lo < hi");
  }
  switch (type) {
    case VoxelType::kUInt8:
      fill_from_native(v, static_cast<const uint8_t*>(src), w[0], w[1]);
      break;
    case VoxelType::kUInt16:
      fill_from_native(v, static_cast<const uint16_t*>(src), w[0], w[1]);
      break;
    case VoxelType::kInt16:
      fill_from_native(v, static_cast<const int16_t*>(src), w[0], w[1]);
      break;
    case VoxelType::kFloat32:
      fill_from_native(v, static_cast<const float*>(src), w[0], w[1]);
      break;
  }
}

Volume load_raw(const std::string& path, const RawLayout& layout, const LoadOptions& opt) {
  // Sizes are checked against the file before anything is allocated.
  const uint64_t count = check_volume_shape(layout.dims, layout.spacing, path, opt.max_bytes);
  const int tsize = voxel_type_size(layout.type);
  const int64_t fsize = file_size(path);
  if (fsize == -1) throw input_error(path, "cannot open file");
  if (fsize == -2) throw input_error(path, "not a regular file");
  const int64_t want = int64_t(count) * tsize;
  if (layout.header_bytes < 0) throw param_error("raw header bytes must not be negative");
  const int64_t have = fsize - layout.header_bytes;
  if (have < want)
    throw input_error(path, "truncated raw data: " + std::to_string(have) + " bytes, " + std::to_string(want) +
                                " expected for the given dims and type");
  if (have > want)
    throw input_error(path, "raw data larger than the given dims and type: " + std::to_string(have) + " bytes, " +
                                std::to_string(want) + " expected");
  Volume v = make_volume(layout.dims, layout.spacing, path, opt.max_bytes);
  std::ifstream f(path, std::ios::binary);
  if (!f) throw input_error(path, "cannot open file");
  f.seekg(layout.header_bytes);
  std::vector<uint8_t> buf{};
  buf.resize(size_t(want));
  f.read(reinterpret_cast<char*>(buf.data()), want);
  if (f.gcount() != want) throw input_error(path, "read error");
  if (tsize > 1 && layout.big_endian == host_is_little()) swap_bytes(buf.data(), v.voxel_count(), tsize);
  convert_native(v, buf.data(), layout.type, opt);
  return v;
}

Volume load_nrrd(const std::string& path, const LoadOptions& opt) {
  const int64_t fsize = file_size(path);
  if (fsize == -1) throw input_error(path, "cannot open file");
  if (fsize == -2) throw input_error(path, "not a regular file");
  const int64_t attached_offset = check_nrrd_header(path);
  // Read the header first, without data, to check sizes before allocating.
  std::unique_ptr<NrrdIoState, NrrdIoState* (*)(NrrdIoState*)> nio(nrrdIoStateNew(), nrrdIoStateNix);
  nrrdIoStateSet(nio.get(), nrrdIoStateSkipData, AIR_TRUE);
  std::unique_ptr<Nrrd, Nrrd* (*)(Nrrd*)> hdr(nrrdNew(), nrrdNuke);
  if (nrrdLoad(hdr.get(), path.c_str(), nio.get())) throw input_error(path, "bad NRRD header: " + biff_message());
  if (hdr->dim != 3)
    throw input_error(path, "NRRD dimension is " + std::to_string(hdr->dim) + ", only 3D scalar volumes are supported");
  VoxelType type;
  switch (hdr->type) {
    case nrrdTypeUChar:
      type = VoxelType::kUInt8;
      break;
    case nrrdTypeUShort:
      type = VoxelType::kUInt16;
      break;
    case nrrdTypeShort:
      type = VoxelType::kInt16;
      break;
    case nrrdTypeFloat:
      type = VoxelType::kFloat32;
      break;
    default:
      throw input_error(path, std::string("unsupported NRRD type '") + airEnumStr(nrrdType, hdr->type) +
                                  "' (use uint8, uint16, int16 or float)");
  }
  std::array<int64_t, 3> dims{};
  std::array<double, 3> spacing{};
  int unset = 0;
  for (int a = 0; a < 3; ++a) unset += std::isnan(hdr->axis[a].spacing) && hdr->spaceDim == 0;
  // teem reads "nan" as "no spacing"; a header that gives some axes a spacing
  // and not others is a mistake, not unit voxels.
  if (unset != 0 && unset != 3) throw input_error(path, "spacing is missing or NaN on some axes");
  for (int a = 0; a < 3; ++a) {
    dims[a] = int64_t(hdr->axis[a].size);
    double s = 0;
    double vec[NRRD_SPACE_DIM_MAX];
    int status = nrrdSpacingCalculate(hdr.get(), unsigned(a), &s, vec);
    // "spacings:" gives s directly; "space directions:" gives the vector length.
    // Orientation is not applied (Volume::orientation): the volume is always axis-aligned.
    if (status == nrrdSpacingStatusNone)
      s = 1.0;  // no spacing given: unit voxels
    else if (status != nrrdSpacingStatusScalarNoSpace && status != nrrdSpacingStatusScalarWithSpace &&
             status != nrrdSpacingStatusDirection)
      throw input_error(path, "axis " + std::to_string(a) + " has an unusable spacing");
    spacing[a] = s;
  }
  const uint64_t count = check_volume_shape(dims, spacing, path, opt.max_bytes);  // no allocation yet
  const int64_t want = int64_t(count) * voxel_type_size(type);
  // Teem does not complain when a detached raw data file is longer than the header says, nor
  // when a gzip stream is followed by junk, and it would allocate what a header claims before
  // finding the data short: check the data against the header here, before allocating. A
  // detached data file is named relative to the header's directory.
  const bool detached = nio->dataFNArr->len == 1;
  std::string dn = path;
  int64_t offset = 0;
  if (detached) {
    dn = static_cast<char**>(nio->dataFNArr->data)[0];
    if (!dn.empty() && dn[0] != '/') dn = dir_of(path) + dn;
  } else if (nio->dataFNArr->len == 0) {
    offset = attached_offset;
    if (offset < 0) throw input_error(path, "bad NRRD header: no empty line ends the header before its data");
  }
  if (detached) {  // a FIFO or device would block or never end
    const int64_t ds = file_size(dn);
    if (ds == -1) throw input_error(path, "data file " + dn + " cannot be opened");
    if (ds == -2) throw input_error(path, "data file " + dn + " is not a regular file");
  }
  // Raw data: exactly the implied bytes after a byte skip (teem only warns about extra bytes, on
  // stderr, and goes on), attached or detached. A line skip or a skip from the end (-1) leaves the
  // exact length unknown; teem then checks that there is enough.
  if (nio->dataFNArr->len <= 1 && nio->encoding == nrrdEncodingRaw && nio->lineSkip == 0 && nio->byteSkip >= 0 &&
      offset >= 0) {
    const int64_t have = (detached ? file_size(dn) : fsize - offset) - int64_t(nio->byteSkip);
    const std::string skip = nio->byteSkip ? " after a byte skip of " + std::to_string(nio->byteSkip) : "";
    if (have != want)
      throw input_error(path, (detached ? "data file " + dn : std::string("attached data")) + " has " +
                                  std::to_string(have) + " bytes" + skip + ", the header implies " +
                                  std::to_string(want));
  }
  // teem's bzip2 reader leaks its stream state on corrupt data (found by fuzzing), and nothing
  // here needs bzip2: the datasets and the README's formats are raw and gzip (and teem's text).
  if (nio->encoding == nrrdEncodingBzip2)
    throw input_error(path, "bzip2-encoded NRRD data is not supported (use raw or gzip encoding)");
  if (nio->dataFNArr->len <= 1 && nio->byteSkip == 0 && nio->lineSkip == 0 && offset >= 0) {
    if (nio->encoding == nrrdEncodingGzip) {
      const GzipInfo g = inspect_gzip(dn, uint64_t(offset), uint64_t(want));
      if (g.out_bytes != uint64_t(want))
        throw input_error(path, "gzip data " +
                                    std::string(g.out_bytes > uint64_t(want)
                                                    ? "holds more than"
                                                    : "holds " + std::to_string(g.out_bytes) + " bytes, not") +
                                    " the " + std::to_string(want) + " bytes the header implies");
      if (!g.complete) throw input_error(path, "gzip data stream is truncated or corrupt");
      if (g.trailing > 0)
        throw input_error(path, "gzip data is followed by " + std::to_string(g.trailing) + " bytes of junk");
    }
  }
  Volume v = make_volume(dims, spacing, path, opt.max_bytes);
  std::unique_ptr<Nrrd, Nrrd* (*)(Nrrd*)> nrrd(nrrdNew(), nrrdNuke);
  if (nrrdLoad(nrrd.get(), path.c_str(), nullptr)) throw input_error(path, "cannot read NRRD data: " + biff_message());
  if (nrrdElementNumber(nrrd.get()) != v.voxel_count())
    throw input_error(path, "NRRD data size disagrees with the header");
  convert_native(v, nrrd->data, type, opt);  // teem has already fixed endianness
  v.orientation = orientation_of(*hdr);
  return v;
}

Volume load_volume(const std::string& spec, const std::optional<RawLayout>& raw, const LoadOptions& opt) {
  if (spec.rfind("gen:", 0) == 0) {
    if (opt.window)
      throw param_error(
          "--window applies to volumes read from files (gen: volumes are generated in "
          "the 16-bit datapath range)");
    return generate_volume(spec);
  }
  auto ends_with = [&](const char* e) {
    size_t n = std::strlen(e);
    return spec.size() >= n && spec.compare(spec.size() - n, n, e) == 0;
  };
  if (ends_with(".nrrd") || ends_with(".nhdr")) {
    if (raw) throw param_error("raw layout options given for a NRRD file " + spec);
    return load_nrrd(spec, opt);
  }
  if (!raw)
    throw input_error(spec,
                      "unknown volume format: give a .nrrd/.nhdr file, gen:<kind>:<n>, or a raw file "
                      "with --raw-dims and --raw-type");
  return load_raw(spec, *raw, opt);
}

}  // namespace vrw
