// The vrw command line as scripts see it: exit codes, one-line errors on
// stderr naming the problem, and no output file left behind on failure.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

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
  write_file(hdr, "NRRD0004\ntype: double\ndimension: 3\nsizes: 5 5 5\nendian: little\nencoding: raw\ndata file: " +
                      raw + "\n");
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
  expect_failure("render gen:ml:16 --view-up 0,1", 2, "--view-up", out);
  expect_failure("hybrid gen:ml:16 --repeat 0", 2, "--repeat", out);
  expect_failure("hybrid gen:ml:16 --abc-samples 8", 2, "ABC gradient", out);
  expect_failure("hybrid gen:ml:16 --preclassified --perspective", 2, "pre-classified", out);
  expect_failure("hybrid gen:ml:16 --preclassified --bits weight=6", 2, "pre-classified", out);
  expect_failure("object-order gen:ml:16 --repeat 1001", 2, "--repeat", out);
  expect_failure("render gen:ml:16 --view-up 0,0,0", 2, "view-up", out);
  const CliRun r = run("render gen:ml:16 -q -o /nonexistent-dir/out.png");
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("/nonexistent-dir/out.png"), std::string::npos) << r.err;
  EXPECT_EQ(run("nosuchcommand").code, 2);
  EXPECT_EQ(run("info " + kData + "missing.nhdr").code, 3);
}

// hybrid --preclassified: the classification is made by the first frame and kept for the rest.
TEST(Cli, HybridPreclassifiedClassifiesOnce) {
  const std::string png = tmp("preclassified.png");
  ASSERT_EQ(
      run("hybrid gen:ml:24 --size 24x24 --azimuth 30 --elevation 20 --preclassified --repeat 2 -q -o " + png).code, 0);
  std::ifstream f(tmp("preclassified.json"));
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["params"]["preclassified"], true);
  EXPECT_GT(j["stats"]["classified_voxels"].get<long long>(), 0);
}

// --repeat on every caster: N frames, the median in the stats and all N beside it.
TEST(Cli, RepeatReportsEveryFrame) {
  for (const char* caster : {"render", "hybrid", "object-order", "vfray"}) {
    const std::string png = tmp(std::string("repeat_") + caster + ".png");
    ASSERT_EQ(run(std::string(caster) + " gen:ml:16 --size 16x16 --repeat 3 -q -o " + png).code, 0) << caster;
    std::ifstream f(tmp(std::string("repeat_") + caster + ".json"));
    const auto j = nlohmann::json::parse(f);
    ASSERT_EQ(j["seconds_all"].size(), 3u) << caster;
    std::vector<double> all = j["seconds_all"];
    std::sort(all.begin(), all.end());
    EXPECT_EQ(j["stats"]["seconds"], all[1]) << caster;  // the median (seconds_all is in frame order)
  }
}

TEST(Cli, HelpAndInfo) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("render --help").code, 0);
  EXPECT_EQ(run("info " + kData + "tooth.nrrd").code, 0);
}

// vrw info: a human summary by default, JSON with --json; the default TF it shows is the one a
// render without --tf uses, and the stats JSON's params.tf renders the same image through --tf.
TEST(Cli, InfoShowsTheHistogramAndTheDefaultTfRoundTrips) {
  const std::string txt = tmp("info.txt");
  ASSERT_EQ(std::system((kVrw + " info " + kData + "tooth.nrrd >" + txt).c_str()), 0);
  std::ifstream t(txt);
  const std::string text((std::istreambuf_iterator<char>(t)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("percentiles:"), std::string::npos) << text;
  EXPECT_NE(text.find("(Otsu): 128"), std::string::npos) << text;  // the tooth's noise ends below 128
  const std::string js = tmp("info.json");
  ASSERT_EQ(std::system((kVrw + " info --json " + kData + "tooth.nrrd >" + js).c_str()), 0);
  std::ifstream jf(js);
  const auto info = nlohmann::json::parse(jf);
  EXPECT_EQ(info["values"]["max"], 255);
  ASSERT_TRUE(info.contains("default_tf"));
  // The file's orientation fields are read and reported (not applied).
  EXPECT_NE(text.find("space left-posterior-superior, directions (1,0,0) (0,1,0) (0,0,1)"), std::string::npos) << text;
  EXPECT_EQ(info["orientation"], "space left-posterior-superior, directions (1,0,0) (0,1,0) (0,0,1)");

  const std::string a = tmp("auto.png"), b = tmp("again.png"), tf = tmp("tf.json");
  ASSERT_EQ(run("render " + kData + "tooth.nrrd --size 48x48 -q -o " + a).code, 0);
  std::ifstream sf(tmp("auto.json"));
  const auto stats = nlohmann::json::parse(sf);
  EXPECT_EQ(stats["params"]["tf"], info["default_tf"]);
  write_file(tf, stats["params"]["tf"].dump());
  ASSERT_EQ(run("render " + kData + "tooth.nrrd --size 48x48 --tf " + tf + " -q -o " + b).code, 0);
  EXPECT_EQ(run("compare " + a + " " + b).code, 0);
}

// --fst turns the model's VCD into GTKWave's FST (the VCD is gone); the stats give its size.
TEST(Cli, FstWaveformAndItsSize) {
  if (std::system("command -v vcd2fst >/dev/null 2>&1") != 0) GTEST_SKIP() << "vcd2fst (gtkwave) not installed";
  const std::string stem = tmp("wave"), out = tmp("wave.png");
  const CliRun r = run("kit-passthrough --vcd " + stem + ".vcd --fst -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(exists(stem + ".fst"));
  EXPECT_FALSE(exists(stem + ".vcd"));
  std::ifstream f(tmp("wave.json"));
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["waveform"]["format"], "fst");
  EXPECT_GT(j["waveform"]["bytes"].get<long>(), 100);
  expect_failure("kit-passthrough --fst", 2, "--fst needs --vcd", tmp("nofst.png"));
}

// A run that writes a PNG never loads OpenImageIO (its ~260 libraries cost 0.6-0.9 s and 130 MiB
// at start-up); an EXR or a comparison loads it on demand.
TEST(Cli, PngRunsDoNotLoadOpenImageIo) {
  auto loads_oiio = [](const std::string& args) {
    const std::string log = tmp("ld.txt");
    const std::string cmd = "LD_DEBUG=files " + kVrw + " " + args + " >/dev/null 2>" + log;
    EXPECT_EQ(std::system(cmd.c_str()), 0) << args;
    std::ifstream f(log);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return text.find("libOpenImageIO") != std::string::npos;
  };
  EXPECT_FALSE(loads_oiio("--help"));
  EXPECT_FALSE(loads_oiio("render gen:ml:16 --size 16x16 -q -o " + tmp("plain.png")));
  EXPECT_TRUE(loads_oiio("render gen:ml:16 --size 16x16 -q -o " + tmp("float.exr")));
  EXPECT_TRUE(loads_oiio("compare " + tmp("plain.png") + " " + tmp("plain.png")));
}

// --trace-from/--trace-cycles keep a window of clock cycles: the same signals, time steps only
// inside the window, the values at its start as a $dumpvars; the image is the run's own.
TEST(Cli, TraceWindowKeepsOnlyTheCyclesAsked) {
  const std::string full = tmp("full"), win = tmp("win");
  ASSERT_EQ(run("kit-passthrough --vcd " + full + ".vcd -q -o " + full + ".png").code, 0);
  ASSERT_EQ(run("kit-passthrough --vcd " + win + ".vcd --trace-from 20 --trace-cycles 10 -q -o " + win + ".png").code,
            0);
  auto steps = [](const std::string& path, std::string* header) {
    std::ifstream f(path);
    std::vector<long long> t;
    bool in_header = true;
    for (std::string line; std::getline(f, line);) {
      if (in_header) {
        *header += line + "\n";
        in_header = line.find("$enddefinitions") == std::string::npos;
      } else if (!line.empty() && line[0] == '#') {
        t.push_back(std::stoll(line.substr(1)));
      }
    }
    return t;
  };
  std::string hf, hw;
  const auto tf = steps(full + ".vcd", &hf), tw = steps(win + ".vcd", &hw);
  // The same variables (the $date block is padded differently: its text is the same).
  EXPECT_EQ(hf.substr(hf.find("$version")), hw.substr(hw.find("$version")));
  ASSERT_GE(tf.size(), 60u);
  ASSERT_GE(tw.size(), 2u);
  // The clock's period from the full dump: two time steps per cycle.
  const long long period = tf[3] - tf[1];
  EXPECT_EQ(tw.front(), 20 * period);
  EXPECT_EQ(tw.back(), 30 * period);
  EXPECT_LT(tw.size(), 25u);
  EXPECT_EQ(run("compare " + full + ".png " + win + ".png").code, 0);
  expect_failure("kit-passthrough --trace-cycles 0 --vcd " + win + "2.vcd", 2, "--trace-cycles > 0", tmp("tw.png"));
  expect_failure("kit-passthrough --trace-from 5", 2, "need --vcd", tmp("tw.png"));
}

// Issue 14's corpus: inputs that used to be accepted, or refused only after memory was spent.
TEST(Cli, BadInputsAreRefusedBeforeMemoryIsSpent) {
  const std::string out = tmp("bad14.png");
  // A detached header names its data file relative to its own directory, wherever vrw runs.
  const std::string dir = tmp("nrrddir");
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  write_file(dir + "/d.raw", std::string(1001, '\x10'));
  write_file(dir + "/h.nhdr",
             "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 10 10 10\nencoding: raw\ndata file: d.raw\n");
  expect_failure("render " + dir + "/h.nhdr", 3, "has 1001 bytes, the header implies 1000", out);
  // gzip data followed by junk, and a small gzip file whose header claims a huge volume.
  ASSERT_EQ(std::system(("head -c 1000 /dev/zero | gzip -c > " + dir + "/z.raw.gz").c_str()), 0);
  ASSERT_EQ(
      std::system(("cp " + dir + "/z.raw.gz " + dir + "/j.raw.gz && printf junk >> " + dir + "/j.raw.gz").c_str()), 0);
  write_file(dir + "/j.nhdr",
             "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 10 10 10\nencoding: gzip\ndata file: j.raw.gz\n");
  expect_failure("render " + dir + "/j.nhdr", 3, "followed by 4 bytes of junk", out);
  write_file(dir + "/big.nhdr",
             "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\ndata file: z.raw.gz\n");
  expect_failure("render " + dir + "/big.nhdr", 3, "holds 1000 bytes", out);
  // A raw file far smaller than its dims is refused from its size, before 2 GiB are allocated
  // (under a 1.5 GiB address-space limit an allocation would fail as "out of memory").
  const std::string small = tmp("small.raw");
  write_file(small, std::string(100, '\x01'));
  {
    const std::string errf = tmp("ulimit.err");
    const int st = std::system(
        ("ulimit -v 1500000; " + kVrw + " render " + small + " --raw-dims 1024,1024,1024 -q -o " + out + " 2>" + errf)
            .c_str());
    std::ifstream f(errf);
    const std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(WEXITSTATUS(st), 3) << err;
    EXPECT_NE(err.find("truncated raw data"), std::string::npos) << err;
  }
  // Parameters that used to run to a blank image or be ignored.
  expect_failure("render gen:ml:16 --step 1e-9", 2, "step 1e-09 must be between 0.001 and 1000 voxels", out);
  expect_failure("render gen:ml:16 --window 10:5", 2, "window", out);
  expect_failure("render gen:ml:16 --window 1:5", 2, "--window applies to volumes read from files", out);
  expect_failure("cube3 gen:ml:16 --bus-width -1", 2, "--bus-width", out);
  expect_failure("cube3 --table3 --table3-bus-width 0", 2, "--table3-bus-width", out);
  // A VTK file with an absurd cell type names it, without an integer overflow.
  const std::string vtk = tmp("bad.vtk");
  write_file(
      vtk,
      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n1e12\n");
  expect_failure("vfray " + vtk, 3, "VTK type 1000000000000 (not a VTK cell type)", out);
}

TEST(Cli, AFailedModelRunLeavesNoWaveform) {
  const std::string vcd = tmp("fail.vcd"), out = tmp("fail.png");
  std::remove(vcd.c_str());
  const CliRun r = run("kit-passthrough --shift 20 --vcd " + vcd + " -q -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(exists(vcd)) << "a failed run left its VCD";
  EXPECT_NE(std::system(("ls " + tmp("fail") + ".partial-* >/dev/null 2>&1").c_str()), 0) << "partial VCD left";
  const CliRun ok = run("kit-passthrough --vcd " + vcd + " -q -o " + out);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(exists(vcd));
}
