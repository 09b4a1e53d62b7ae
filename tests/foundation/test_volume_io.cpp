// Volume readers and generators: the real datasets load with the right dims,
// spacing and checksum (and voxels agree with an independent read of the raw
// bytes); raw layouts, endianness and the documented type mapping; generated
// volumes match their formulas; bad files fail with a clear Error.
#include <gtest/gtest.h>

#include <unistd.h>
#include <zlib.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>

#include "reference/error.h"
#include "reference/generators.h"
#include "reference/volume_io.h"

using namespace vrw;

namespace {

const std::string kData = VRW_DATA_DIR;
const std::string kRegular = kData + "/regular/";

std::string tmp_path(const std::string& name) {
  return testing::TempDir() + "vrw_" + std::to_string(getpid()) + "_" + name;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

void write_text(const std::string& path, const std::string& s) {
  std::ofstream f(path);
  f << s;
}

ExitCode code_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "error must be one line: " << e.what();
    return e.code();
  }
  return kExitOk;
}

}  // namespace

struct DatasetCase {
  const char* file;
  std::array<int, 3> dims;
  std::array<double, 3> spacing;
  uint64_t checksum;  // FNV-1a of the datapath voxels, recorded when the reader was verified
};

void PrintTo(const DatasetCase& c, std::ostream* os) { *os << c.file; }

class RealDatasets : public testing::TestWithParam<DatasetCase> {};

TEST_P(RealDatasets, LoadWithDimsSpacingAndChecksum) {
  const auto& c = GetParam();
  const Volume v = load_volume(kRegular + c.file);
  EXPECT_EQ(v.dims, c.dims);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(v.spacing[a], c.spacing[a]);
  EXPECT_EQ(v.checksum(), c.checksum);
}

INSTANTIATE_TEST_SUITE_P(
    Regular, RealDatasets,
    testing::Values(DatasetCase{"neghip_64x64x64_uint8.nhdr", {64, 64, 64}, {1, 1, 1}, 4288039000614425649ull},
                    DatasetCase{"engine_256x256x128_uint8.nhdr", {256, 256, 128}, {1, 1, 1}, 17903856748979213777ull},
                    DatasetCase{"tooth.nrrd", {103, 94, 161}, {1, 1, 1}, 9466271681303233397ull},
                    DatasetCase{"headsq_64x64x93_int16le.nhdr", {64, 64, 93}, {3.2, 3.2, 1.5}, 9114837931465075601ull},
                    DatasetCase{"hydrogen_64x64x64_float32le.nhdr", {64, 64, 64}, {1, 1, 1}, 3063949645383345091ull}),
    [](const testing::TestParamInfo<DatasetCase>& i) {
      std::string n = i.param.file;
      return n.substr(0, n.find('_') < n.find('.') ? n.find('_') : n.find('.'));
    });

TEST(RealDatasetsIndependent, VoxelsAgreeWithRawBytes) {
  // uint8 detached raw: datapath value = byte * 257.
  const Volume neg = load_volume(kRegular + "neghip_64x64x64_uint8.nhdr");
  std::ifstream f(kRegular + "neghip_64x64x64_uint8.raw", std::ios::binary);
  std::vector<uint8_t> raw(64 * 64 * 64);
  f.read(reinterpret_cast<char*>(raw.data()), std::streamsize(raw.size()));
  for (size_t i = 0; i < raw.size(); i += 997) ASSERT_EQ(neg.data[i], raw[i] * 257) << i;
  // gzip-encoded engine: decompress independently with zlib.
  const Volume eng = load_volume(kRegular + "engine_256x256x128_uint8.nhdr");
  gzFile gz = gzopen((kRegular + "engine_256x256x128_uint8.raw.gz").c_str(), "rb");
  ASSERT_NE(gz, nullptr);
  std::vector<uint8_t> e(256 * 256 * 128);
  ASSERT_EQ(gzread(gz, e.data(), unsigned(e.size())), int(e.size()));
  gzclose(gz);
  for (size_t i = 0; i < e.size(); i += 4099) ASSERT_EQ(eng.data[i], e[i] * 257) << i;
  // int16 little-endian: value + 32768.
  const Volume hs = load_volume(kRegular + "headsq_64x64x93_int16le.nhdr");
  std::ifstream h(kRegular + "headsq_64x64x93_int16le.raw", std::ios::binary);
  std::vector<uint8_t> hb(64 * 64 * 93 * 2);
  h.read(reinterpret_cast<char*>(hb.data()), std::streamsize(hb.size()));
  for (size_t i = 0; i < hb.size() / 2; i += 577) {
    const int16_t s = int16_t(hb[2 * i] | (hb[2 * i + 1] << 8));
    ASSERT_EQ(hs.data[i], uint16_t(s + 32768)) << i;
  }
}

TEST(RawReader, LayoutsEndiannessAndTypes) {
  const std::string p = tmp_path("be16.raw");
  // 2x2x1 big-endian uint16: 1, 256, 65535, 0.
  write_bytes(p, {0, 1, 1, 0, 255, 255, 0, 0});
  RawLayout l;
  l.dims = {2, 2, 1};
  l.type = VoxelType::kUInt16;
  l.big_endian = true;
  Volume v = load_raw(p, l);
  EXPECT_EQ(v.data, (std::vector<uint16_t>{1, 256, 65535, 0}));
  l.big_endian = false;
  v = load_raw(p, l);
  EXPECT_EQ(v.data, (std::vector<uint16_t>{256, 1, 65535, 0}));
  // float32 maps its min..max to 0..65535.
  const std::string pf = tmp_path("f32.raw");
  std::vector<float> fl = {-2.0f, 0.0f, 2.0f, 1.0f};
  std::vector<uint8_t> fb(16);
  std::memcpy(fb.data(), fl.data(), 16);
  write_bytes(pf, fb);
  l.type = VoxelType::kFloat32;
  v = load_raw(pf, l);
  EXPECT_EQ(v.data, (std::vector<uint16_t>{0, 32768, 65535, 49151}));
  EXPECT_DOUBLE_EQ(v.normalize(0.0), 0.5);
  // An explicit window clamps.
  LoadOptions opt;
  opt.window = std::array<double, 2>{0.0, 1.0};
  v = load_raw(pf, l, opt);
  EXPECT_EQ(v.data, (std::vector<uint16_t>{0, 0, 65535, 65535}));
}

TEST(RawReader, BadInputsFailClearly) {
  const std::string p = tmp_path("small.raw");
  write_bytes(p, std::vector<uint8_t>(100));
  RawLayout l;
  l.dims = {10, 10, 2};
  EXPECT_EQ(code_of([&] { load_raw(p, l); }), kExitInput);  // truncated
  l.dims = {5, 5, 2};
  EXPECT_EQ(code_of([&] { load_raw(p, l); }), kExitInput);  // oversized
  l.dims = {10, 10, 1};
  EXPECT_EQ(code_of([&] { load_raw(p, l); }), kExitOk);
  l.dims = {int64_t(1) << 31, int64_t(1) << 31, int64_t(1) << 31};
  EXPECT_EQ(code_of([&] { load_raw(p, l); }), kExitInput);  // overflow
  l.dims = {4096, 4096, 4096};
  LoadOptions small;
  small.max_bytes = 100 << 20;
  EXPECT_EQ(code_of([&] { load_raw(p, l, small); }), kExitInput);  // exceeds memory
  l.dims = {10, 10, 1};
  for (double s : {0.0, -1.0, std::nan("")}) {
    l.spacing = {1, s, 1};
    EXPECT_EQ(code_of([&] { load_raw(p, l); }), kExitInput) << s;
  }
  l.spacing = {1, 1, 1};
  l.dims = {0, 10, 1};
  EXPECT_EQ(code_of([&] { load_raw(p, l); }), kExitInput);
  EXPECT_EQ(code_of([&] { voxel_type_from_string("int32"); }), kExitUsage);
  EXPECT_EQ(code_of([&] { load_raw(tmp_path("missing.raw"), l); }), kExitInput);
}

TEST(NrrdReader, BadHeadersFailClearly) {
  const std::string data = tmp_path("n.raw");
  write_bytes(data, std::vector<uint8_t>(64));
  auto hdr = [&](const std::string& name, const std::string& body) {
    const std::string p = tmp_path(name);
    write_text(p, "NRRD0004\n" + body + "data file: " + data + "\n");
    return p;
  };
  EXPECT_EQ(code_of([&] { load_nrrd(hdr("ok.nhdr", "type: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n")); }),
            kExitOk);
  // Header says more data than the file has; and less.
  EXPECT_EQ(code_of([&] { load_nrrd(hdr("big.nhdr", "type: uint8\ndimension: 3\nsizes: 4 4 8\nencoding: raw\n")); }),
            kExitInput);
  EXPECT_EQ(code_of([&] { load_nrrd(hdr("less.nhdr", "type: uint8\ndimension: 3\nsizes: 4 4 2\nencoding: raw\n")); }),
            kExitInput);
  EXPECT_EQ(code_of([&] { load_nrrd(hdr("dbl.nhdr", "type: double\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n")); }),
            kExitInput);
  EXPECT_EQ(code_of([&] { load_nrrd(hdr("2d.nhdr", "type: uint8\ndimension: 2\nsizes: 8 8\nencoding: raw\n")); }),
            kExitInput);
  for (const char* sp : {"0 1 1", "1 -1 1", "1 1 nan"})
    EXPECT_EQ(code_of([&] {
                load_nrrd(hdr("sp.nhdr", std::string("type: uint8\ndimension: 3\nsizes: 4 4 4\nspacings: ") + sp +
                                             "\nencoding: raw\n"));
              }),
              kExitInput)
        << sp;
  const std::string garbage = tmp_path("garbage.nrrd");
  write_text(garbage, "this is not a nrrd file\n");
  EXPECT_EQ(code_of([&] { load_nrrd(garbage); }), kExitInput);
}

TEST(Generators, MatchTheirFormulas) {
  const Volume ml = make_marschner_lobb(41);
  // Centre voxel (0,0,0): (1 - 0 + a(1 + cos(2 pi fM))) / (2(1+a)) with r = 0.
  const double want = (1 + 0.25 * (1 + std::cos(2 * M_PI * 6))) / 2.5;
  EXPECT_NEAR(ml.at(20, 20, 20) / 65535.0, want, 1.0 / 65535);
  EXPECT_NEAR(marschner_lobb(0, 0, 1), (0.25 * (1 + std::cos(2 * M_PI * 6))) / 2.5, 1e-12);
  const Volume r = make_ramp(11, 1);
  EXPECT_EQ(r.at(3, 5, 7), 32768);  // 5/10 of 65535, rounded
  const Volume s = make_sphere(21, 5);
  EXPECT_EQ(s.at(10, 10, 10), 65535);
  EXPECT_EQ(s.at(0, 0, 0), 0);
  EXPECT_EQ(code_of([] { generate_volume("gen:ml:1"); }), kExitUsage);
  EXPECT_EQ(code_of([] { generate_volume("gen:cube:8"); }), kExitUsage);
  EXPECT_EQ(code_of([] { generate_volume("gen:ml:8x"); }), kExitUsage);
}
