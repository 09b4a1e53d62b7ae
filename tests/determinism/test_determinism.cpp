// Determinism: the same vrw command run twice gives byte-identical images and waveforms, and the
// same stats apart from the host-timing fields below, for every caster and model. Each command
// runs twice in one directory with the same output names (the stats name their outputs); after
// the first run its files move aside, and each file of the second run is compared with its twin.
//
// Host-timing fields (measurements of this machine, documented here and in README's test
// section), left out of the comparison at any depth: keys ending in "_seconds", "_per_second",
// "_per_wall_second", "_per_cpu_second" or "seconds_all" (and "seconds" itself): wall and CPU times and the rates
// computed from them; and keys containing "rss" (resident memory read from the OS). Simulated
// times are not host timing and must match: "frame_seconds" (from cycles), "frame_rate_hz".
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kVrw = std::string(VRW_BINARY_DIR) + "/vrw";
const std::string kData = std::string(VRW_DATA_DIR);

// Fields that come from the simulation, not from the host's clock, despite their names.
const std::set<std::string> kSimulated = {"frame_seconds"};

bool is_host_timing(const std::string& key) {
  if (kSimulated.count(key)) return false;
  auto ends = [&](const std::string& e) {
    return key.size() >= e.size() && key.compare(key.size() - e.size(), e.size(), e) == 0;
  };
  return key == "seconds" || ends("_seconds") || ends("seconds_all") || ends("_per_second") ||
         ends("_per_wall_second") || ends("_per_cpu_second") || key.find("rss") != std::string::npos;
}

// The JSON without host-timing fields, at any depth.
nlohmann::json strip_timing(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!is_host_timing(it.key())) o[it.key()] = strip_timing(it.value());
    return o;
  }
  if (j.is_array()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : j) a.push_back(strip_timing(e));
    return a;
  }
  return j;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::map<std::string, fs::path> files_in(const fs::path& dir) {
  std::map<std::string, fs::path> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) m[e.path().filename().string()] = e.path();
  return m;
}

// Runs `vrw <args>` (with {out} replaced by the run directory) twice and compares what each run
// wrote. `expect` names files that must be among the outputs (so a test cannot pass on nothing).
void expect_deterministic(const std::string& name, std::string args, const std::set<std::string>& expect) {
  const fs::path dir = fs::path(testing::TempDir()) / ("vrw_det_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "first");
  for (size_t p; (p = args.find("{out}")) != std::string::npos;) args.replace(p, 5, dir.string());
  const std::string cmd =
      "cd " + dir.string() + " && " + kVrw + " " + args + " -q >/dev/null 2>" + (dir / "err").string();
  for (int run = 0; run < 2; ++run) {
    const int st = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd << "\n" << slurp(dir / "err");
    fs::remove(dir / "err");
    if (run == 0)
      for (const auto& [n, p] : files_in(dir)) fs::rename(p, dir / "first" / n);
  }
  const auto first = files_in(dir / "first"), second = files_in(dir);
  for (const std::string& e : expect) EXPECT_TRUE(first.count(e)) << name << ": no output " << e;
  ASSERT_EQ(first.size(), second.size()) << name << ": the two runs wrote different files";
  for (const auto& [n, p] : first) {
    ASSERT_TRUE(second.count(n)) << name << ": the second run did not write " << n;
    const std::string a = slurp(p), b = slurp(second.at(n));
    if (fs::path(n).extension() == ".json") {
      EXPECT_EQ(strip_timing(nlohmann::json::parse(a)), strip_timing(nlohmann::json::parse(b)))
          << name << ": " << n << " differs beyond host-timing fields";
    } else {
      EXPECT_TRUE(a == b) << name << ": " << n << " differs between two runs of the same command";
    }
    if (fs::path(n).extension() == ".vcd") {
      // Byte equality could hold by chance (two runs in one second): the kit writes no date.
      const size_t d = a.find("$date\n"), e = a.find("\n$end", d);
      ASSERT_TRUE(d != std::string::npos && e != std::string::npos) << n;
      std::string date = a.substr(d + 6, e - d - 6);
      date.erase(0, date.find_first_not_of(' '));
      date.erase(date.find_last_not_of(' ') + 1);
      EXPECT_EQ(date, "no date (reproducible)") << n << " carries a date";
    }
  }
  fs::remove_all(dir);
}

const std::string kView = " --azimuth 30 --elevation 20";

}  // namespace

TEST(Determinism, RenderFloatAndExr) {
  expect_deterministic("render", "render gen:ml:16 --size 24x24" + kView + " -o {out}/r.png --exr {out}/r.exr",
                       {"r.png", "r.exr", "r.json"});
}
TEST(Determinism, RenderBitAccurateOnRealData) {
  expect_deterministic(
      "render_bits",
      "render " + kData + "/regular/neghip_64x64x64_uint8.nhdr --size 24x24 --bit-accurate" + kView + " -o {out}/r.png",
      {"r.png", "r.json"});
}
TEST(Determinism, RenderPerspectiveMip) {
  expect_deterministic("render_mip",
                       "render gen:sphere:16 --size 24x24 --perspective --projection mip" + kView + " -o {out}/r.png",
                       {"r.png", "r.json"});
}
TEST(Determinism, ObjectOrder) {
  expect_deterministic("object_order", "object-order gen:ml:16 --size 24x24" + kView + " -o {out}/o.png",
                       {"o.png", "o.json"});
}
TEST(Determinism, Hybrid) {
  expect_deterministic("hybrid", "hybrid gen:ml:16 --size 24x24" + kView + " -o {out}/h.png", {"h.png", "h.json"});
}
TEST(Determinism, VfRay) {
  expect_deterministic("vfray", "vfray " + kData + "/tetra/tetraMesh.vtk --size 24x24" + kView + " -o {out}/v.png",
                       {"v.png", "v.json"});
}
TEST(Determinism, Cube3RtlWithWaveform) {
  expect_deterministic("cube3", "cube3 gen:ml:16" + kView + " --vcd {out}/c.vcd -o {out}/c.png",
                       {"c.png", "c.json", "c.vcd"});
}
TEST(Determinism, Cube3Tlm) {
  expect_deterministic("cube3_tlm", "cube3 gen:ml:16 --model tlm" + kView + " -o {out}/c.png", {"c.json"});
}
TEST(Determinism, VogueWithWaveform) {
  expect_deterministic("vogue",
                       "vogue gen:ml:16 --size 16x16 --gradient fast" + kView + " --vcd {out}/g.vcd -o {out}/g.png",
                       {"g.png", "g.json", "g.vcd"});
}
TEST(Determinism, VogueEightUnits) {
  expect_deterministic("vogue8", "vogue gen:ml:16 --size 16x16 --units 8" + kView + " -o {out}/g.png",
                       {"g.png", "g.json"});
}
TEST(Determinism, VirimWithWaveform) {
  expect_deterministic("virim", "virim gen:ml:16 --size 16x16 --step 1" + kView + " --vcd {out}/v.vcd -o {out}/v.png",
                       {"v.png", "v.json", "v.vcd"});
}
TEST(Determinism, CellWithWaveform) {
  expect_deterministic(
      "cell",
      "cell " + kData + "/tetra/tetraMesh.vtk --size 16x16 --spes 2" + kView + " --vcd {out}/e.vcd -o {out}/e.png",
      {"e.png", "e.json", "e.vcd"});
}
TEST(Determinism, KitPassthroughWithWaveform) {
  expect_deterministic("passthrough", "kit-passthrough --vcd {out}/k.vcd -o {out}/k.png", {"k.png", "k.json", "k.vcd"});
}
