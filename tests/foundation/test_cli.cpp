// The vrw command line as scripts see it: exit codes, one-line errors on
// stderr naming the problem, and no output file left behind on failure.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

const std::string kVrw = std::string(VRW_BINARY_DIR) + "/vrw";
const std::string kData = std::string(VRW_DATA_DIR) + "/regular/";

struct CliRun {
  int code;
  std::string err;
};

CliRun run(const std::string& args) {
  // Per-process names: ctest runs tests of this binary in parallel processes.
  static int n = 0;
  const std::string errf = testing::TempDir() + "vrw_cli_err_" + std::to_string(getpid()) + "_" + std::to_string(n++);
  const std::string cmd = kVrw + " " + args + " >/dev/null 2>" + errf;
  const int st = std::system(cmd.c_str());
  std::ifstream f(errf);
  std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, err};
}

bool exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

std::string tmp(const std::string& n) { return testing::TempDir() + "vrw_cli_" + std::to_string(getpid()) + "_" + n; }

void write_file(const std::string& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary);
  f << s;
}

// One line on stderr, mentioning `needle`, the expected exit code, no output.
void expect_failure(const std::string& args, int code, const std::string& needle, const std::string& out) {
  std::remove(out.c_str());
  const CliRun r = run(args + " -q -o " + out);
  EXPECT_EQ(r.code, code) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr lacks '" << needle << "': " << r.err;
  EXPECT_FALSE(exists(out)) << "output left behind by: " << args;
}

}  // namespace

TEST(Cli, RenderWritesImageAndStats) {
  const std::string out = tmp("ok.png");
  const CliRun r = run("render gen:ml:24 --size 32x32 -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(exists(out));
  std::ifstream f(tmp("ok.json"));
  const auto j = nlohmann::json::parse(f);
  EXPECT_GT(j["stats"]["samples"].get<long>(), 0);
  EXPECT_GT(j["stats"]["rays"].get<long>(), 0);
  EXPECT_TRUE(j["stats"].contains("samples_per_second"));
  EXPECT_TRUE(j["stats"].contains("early_terminated_rays"));
  EXPECT_EQ(j["volume"]["dims"][0], 24);
}

TEST(Cli, CompareExitCodes) {
  const std::string a = tmp("a.png"), b = tmp("b.png"), c = tmp("c.png");
  ASSERT_EQ(run("render gen:sphere:24 --size 32x32 -q -o " + a).code, 0);
  ASSERT_EQ(run("render gen:sphere:24 --size 32x32 --azimuth 40 --elevation 30 -q -o " + b).code, 0);
  ASSERT_EQ(run("render gen:sphere:24 --size 33x32 -q -o " + c).code, 0);
  EXPECT_EQ(run("compare " + a + " " + a).code, 0);
  EXPECT_EQ(run("compare --min-psnr 30 " + a + " " + b).code, 0);  // a sphere looks alike from any side...
  EXPECT_EQ(run("render gen:ml:24 --size 32x32 -q -o " + b).code, 0);
  EXPECT_EQ(run("compare " + a + " " + b).code, 1);  // ...but not like Marschner-Lobb
  const CliRun r = run("compare " + a + " " + c);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("sizes differ"), std::string::npos) << r.err;
}

TEST(Cli, BadInputsFailWithOneLine) {
  const std::string out = tmp("bad.png");
  const std::string raw = tmp("vol.raw");
  write_file(raw, std::string(1000, '\x10'));
  expect_failure("render " + raw + " --raw-dims 10,10,20", 3, "truncated", out);
  expect_failure("render " + raw + " --raw-dims 10,10,5", 3, "larger than", out);
  expect_failure("render " + raw + " --raw-dims 10,10,10 --raw-type int32", 2, "unsupported voxel type", out);
  expect_failure("render " + raw + " --raw-dims 2147483647,2147483647,2147483647", 3, "overflow", out);
  expect_failure("render " + raw + " --raw-dims 4096,4096,4096 --max-memory 64", 3, "limit", out);
  expect_failure("render " + raw + " --raw-dims 10,10,10 --spacing 1,0,1", 3, "spacing", out);
  expect_failure("render " + raw + " --raw-dims 10,10,10 --spacing 1,-2,1", 3, "spacing", out);
  expect_failure("render " + raw + " --raw-dims 10,10,10 --spacing 1,nan,1", 3, "spacing", out);
  expect_failure("render " + raw, 3, "unknown volume format", out);
  // NRRD: header disagreeing with its data, unsupported type.
  const std::string hdr = tmp("h.nhdr");
  write_file(hdr, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 10 10 11\nencoding: raw\ndata file: " + raw + "\n");
  expect_failure("render " + hdr, 3, hdr, out);
  write_file(hdr, "NRRD0004\ntype: double\ndimension: 3\nsizes: 5 5 5\nendian: little\nencoding: raw\ndata file: " + raw + "\n");
  expect_failure("render " + hdr, 3, "unsupported NRRD type", out);
  // Transfer functions out of order or out of range (uint8 data: 0..255).
  const std::string nh = kData + "neghip_64x64x64_uint8.nhdr";
  expect_failure("render " + nh + " --opacity 100:0.5,50:0.2", 2, "out of order", out);
  expect_failure("render " + nh + " --opacity 300:0.5", 2, "outside the data range", out);
  expect_failure("render " + nh + " --opacity 100:1.5", 2, "outside [0, 1]", out);
  // Unknown options, bad parameters, unwritable output.
  expect_failure("render gen:ml:16 --frobnicate", 2, "frobnicate", out);
  expect_failure("render gen:ml:16 --step 0", 2, "step", out);
  expect_failure("render gen:ml:16 --bits weight=40", 2, "weight_bits", out);
  expect_failure("render gen:ml:16 --size 0x10", 2, "image size", out);
  const CliRun r = run("render gen:ml:16 -q -o /nonexistent-dir/out.png");
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("/nonexistent-dir/out.png"), std::string::npos) << r.err;
  EXPECT_EQ(run("nosuchcommand").code, 2);
  EXPECT_EQ(run("info " + kData + "missing.nhdr").code, 3);
}

TEST(Cli, HelpAndInfo) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("render --help").code, 0);
  EXPECT_EQ(run("info " + kData + "tooth.nrrd").code, 0);
}
