// vrw sweep and vrw report through the real binary (issue 13): spec expansion (cross, zip,
// ranges, deterministic ids), resume, failure recording, the CSV, bad-input refusals, the plots
// (when Debian's python3-matplotlib is installed) and the report's images. Tiny sizes
// (gen:ml:16, 16x16 images) keep each test to a second or two.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keeps the specs' key order: axes and fields are ordered
const std::string kVrw = std::string(VRW_BINARY_DIR) + "/vrw";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

struct VrwRun {
  int code;
  std::string out, err;
};

class Sweep : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(testing::TempDir()) / ("vrw_sweep_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write_spec(const std::string& name, const json& spec) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << spec.dump(2);
    return p;
  }
  VrwRun vrw(const std::string& args, const std::string& env = "") {
    const std::string cmd =
        env + kVrw + " " + args + " >" + (dir_ / "out.txt").string() + " 2>" + (dir_ / "err.txt").string();
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(dir_ / "out.txt"), slurp(dir_ / "err.txt")};
  }
  std::vector<json> dry_run(const fs::path& spec) {
    const VrwRun r = vrw("sweep " + spec.string() + " --dry-run");
    EXPECT_EQ(r.code, 0) << r.err;
    std::vector<json> v;
    std::stringstream ss(r.out);
    for (std::string line; std::getline(ss, line);) v.push_back(json::parse(line));
    return v;
  }
  fs::path dir_;
};

// A render sweep of four tiny points.
json render_spec() {
  return {{"command", "render"},
          {"args", json::array({"gen:ml:16"})},
          {"options", {{"--size", "16x16"}}},
          {"axes", {{"--azimuth", {0, 30}}, {"--elevation", {0, 10}}}},
          {"fields", {{"rays", "/stats/rays"}, {"samples", "/stats/samples"}, {"missing", "/no/such/field"}}}};
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p, std::vector<std::string>* header) {
  std::stringstream ss(slurp(p));
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {  // the cells used here have no quotes or commas
    std::vector<std::string> c;
    std::stringstream s(l);
    for (std::string x; std::getline(s, x, ',');) c.push_back(x);
    if (!l.empty() && l.back() == ',') c.push_back("");
    return c;
  };
  if (!std::getline(ss, line)) return rows;
  *header = split(line);
  while (std::getline(ss, line)) {
    const auto c = split(line);
    std::map<std::string, std::string> r;
    for (size_t i = 0; i < header->size() && i < c.size(); ++i) r[(*header)[i]] = c[i];
    rows.push_back(r);
  }
  return rows;
}

TEST_F(Sweep, ExpansionCrossesZipsAndRanges) {
  json spec = {
      {"command", "render"},
      {"args", json::array({"gen:ml:16"})},
      {"options", {{"--size", "16x16"}, {"--no-shading", true}}},
      {"axes",
       {{"--azimuth", {0, 30}}, {"--elevation", "0/20/10"}, {"--zoom", "0.5/0.7/0.1"}, {"--step", {0.5, 1, 0.25}}}},
      {"zip", json::array({json::array({"--zoom", "--step"})})}};
  const auto pts = dry_run(write_spec("s.json", spec));
  // azimuth (2) x elevation (3) x zipped {zoom, step} (3).
  ASSERT_EQ(pts.size(), 18u);
  std::set<std::string> ids;
  for (const auto& p : pts) ids.insert(p["id"].get<std::string>());
  EXPECT_EQ(ids.size(), 18u);
  EXPECT_EQ(pts[0]["params"]["azimuth"], 0);
  EXPECT_EQ(pts[0]["params"]["elevation"], 0);
  EXPECT_EQ(pts[3]["params"]["elevation"], 10);  // the zip group is the fastest dimension
  EXPECT_EQ(pts[17]["params"]["azimuth"], 30);
  EXPECT_EQ(pts[17]["params"]["elevation"], 20);  // the range is inclusive, integers stay integers
  // Zipped axes move together; the float range prints as 0.6, not 0.6000000000000001.
  EXPECT_DOUBLE_EQ(pts[1]["params"]["zoom"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(pts[1]["params"]["step"].get<double>(), 1.0);
  const auto argv = pts[1]["argv"].get<std::vector<std::string>>();
  const std::vector<std::string> head = {"render", "gen:ml:16",   "--size", "16x16",  "--no-shading", "--azimuth",
                                         "0",      "--elevation", "0",      "--zoom", "0.6",          "--step",
                                         "1"};
  ASSERT_GE(argv.size(), head.size());
  EXPECT_EQ(std::vector<std::string>(argv.begin(), argv.begin() + long(head.size())), head);
  // Ids are deterministic: the same spec with its base options in another order gives the same ids;
  // another value gives another id.
  json reordered = spec;
  reordered["options"] = json::object({{"--no-shading", true}, {"--size", "16x16"}});
  const auto again = dry_run(write_spec("r.json", reordered));
  ASSERT_EQ(again.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(again[i]["id"], pts[i]["id"]);
  json other = spec;
  other["options"]["--size"] = "17x16";
  const auto moved = dry_run(write_spec("o.json", other));
  EXPECT_NE(moved[0]["id"], pts[0]["id"]);
}

TEST_F(Sweep, ResultsCsvAndResume) {
  const fs::path spec = write_spec("s.json", render_spec());
  const fs::path out = dir_ / "out";
  VrwRun r = vrw("sweep " + spec.string() + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 points: 4 run, 0 skipped, 0 failed"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");  // no progress bar when stderr is not a terminal
  std::vector<std::string> header;
  auto rows = read_csv(out / "results.csv", &header);
  EXPECT_EQ(header, (std::vector<std::string>{"id", "azimuth", "elevation", "status", "exit_code", "rays", "samples",
                                              "missing", "error"}));
  ASSERT_EQ(rows.size(), 4u);
  const auto pts = dry_run(spec);
  std::map<std::string, fs::file_time_type> stamp;
  for (size_t i = 0; i < 4; ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(row.at("id"), pts[i]["id"].get<std::string>());  // the spec's order
    EXPECT_EQ(row.at("azimuth"), pts[i]["params"]["azimuth"].dump());
    EXPECT_EQ(row.at("status"), "ok");
    EXPECT_EQ(row.at("exit_code"), "0");
    EXPECT_EQ(row.at("missing"), "");
    EXPECT_EQ(row.at("error"), "");
    // The fields are the point's own stats.
    const json st = json::parse(slurp(out / "points" / row.at("id") / "stats.json"));
    EXPECT_EQ(row.at("rays"), std::to_string(st["stats"]["rays"].get<long long>()));
    EXPECT_EQ(row.at("samples"), std::to_string(st["stats"]["samples"].get<long long>()));
    EXPECT_GT(std::stoll(row.at("samples")), 0);
    EXPECT_TRUE(fs::exists(out / "points" / row.at("id") / "image.png"));
    stamp[row.at("id")] = fs::last_write_time(out / "points" / row.at("id") / "result.json");
  }
  // Different views: the samples differ between at least two points.
  std::set<std::string> samples;
  for (const auto& row : rows) samples.insert(row.at("samples"));
  EXPECT_GT(samples.size(), 1u);
  // The JSON-lines file holds the same points.
  std::stringstream jl(slurp(out / "results.jsonl"));
  size_t n = 0;
  for (std::string line; std::getline(jl, line); ++n) {
    const json j = json::parse(line);
    EXPECT_EQ(j["id"], rows[n].at("id"));
    EXPECT_EQ(j["fields"]["rays"].dump(), rows[n].at("rays"));
  }
  EXPECT_EQ(n, 4u);

  // Resume: nothing starts, no result is rewritten, the CSV is the same.
  const std::string csv = slurp(out / "results.csv");
  r = vrw("sweep " + spec.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 points: 0 run, 4 skipped"), std::string::npos) << r.out;
  for (const auto& [id, t] : stamp) EXPECT_EQ(fs::last_write_time(out / "points" / id / "result.json"), t);
  EXPECT_EQ(slurp(out / "results.csv"), csv);
  // A removed result reruns just that point; --force reruns all.
  fs::remove(out / "points" / rows[2].at("id") / "result.json");
  r = vrw("sweep " + spec.string() + " --out " + out.string());
  EXPECT_NE(r.out.find("4 points: 1 run, 3 skipped"), std::string::npos) << r.out;
  r = vrw("sweep " + spec.string() + " --out " + out.string() + " --force -q");
  EXPECT_EQ(r.out, "");  // --quiet
  EXPECT_NE(fs::last_write_time(out / "points" / rows[0].at("id") / "result.json"), stamp[rows[0].at("id")]);
}

TEST_F(Sweep, FailedPointIsRecorded) {
  json spec = render_spec();
  spec["axes"] = {{"--step", {0.5, -1}}};
  const fs::path out = dir_ / "out";
  const VrwRun r = vrw("sweep " + write_spec("s.json", spec).string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;  // a failing point is not fatal
  EXPECT_NE(r.out.find("2 points: 2 run, 0 skipped, 1 failed"), std::string::npos) << r.out;
  std::vector<std::string> header;
  const auto rows = read_csv(out / "results.csv", &header);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_EQ(rows[1].at("step"), "-1");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_EQ(rows[1].at("exit_code"), "2");
  EXPECT_EQ(rows[1].at("rays"), "");
  // The child's one error line, as it printed it.
  const std::string err = slurp(out / "points" / rows[1].at("id") / "stderr.txt");
  EXPECT_NE(err.find("step -1"), std::string::npos) << err;
  EXPECT_EQ(rows[1].at("error") + "\n", err);
}

TEST_F(Sweep, BadInputIsRefusedAndStartsNothing) {
  const fs::path out = dir_ / "out";
  auto refuse = [&](const json& spec, const std::string& extra, const std::string& expect) {
    const VrwRun r = vrw("sweep " + write_spec("bad.json", spec).string() + " --out " + out.string() + " " + extra);
    EXPECT_EQ(r.code, 2) << expect << ": " << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
    EXPECT_FALSE(fs::exists(out)) << expect;                              // nothing started
  };
  json s = render_spec();
  s["command"] = "no-such-command";
  refuse(s, "", "unknown subcommand \"no-such-command\"");
  s = render_spec();
  s["axes"]["--bus-width"] = {8, 16};
  refuse(s, "", "axis --bus-width is not an option of vrw render");
  s = render_spec();
  s["options"]["--warp-factor"] = 9;
  refuse(s, "", "option --warp-factor is not an option of vrw render");
  s = render_spec();
  s["axes"]["--zoom"] = json::array();
  refuse(s, "", "axis --zoom is empty");
  s["axes"]["--zoom"] = "2/1/1";
  refuse(s, "", "range \"2/1/1\"");
  s = render_spec();
  s["axes"]["--zoom"] = "1/600/1";  // 4 x 600 points
  refuse(s, "", "2400 points exceed --max-points 1000 (pass --yes to run them)");
  const VrwRun yes = vrw("sweep " + write_spec("big.json", s).string() + " --yes --dry-run");  // --yes lifts it
  EXPECT_EQ(yes.code, 0) << yes.err;
  EXPECT_EQ(std::count(yes.out.begin(), yes.out.end(), '\n'), 2400);
  s = render_spec();
  s["zip"] = json::array({json::array({"--azimuth", "--size"})});
  refuse(s, "", "zip names --size, which is not an axis");
  s = render_spec();
  s["axes"]["--output"] = {"a.png"};
  refuse(s, "", "axis --output is set by the sweep");
  s = render_spec();
  s["colour"] = 1;
  refuse(s, "", "unknown key \"colour\"");
  {
    std::ofstream(dir_ / "notjson.json") << "{\"command\": ";
    const VrwRun r = vrw("sweep " + (dir_ / "notjson.json").string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("bad JSON"), std::string::npos) << r.err;
  }
  // An unwritable output folder: under a regular file.
  std::ofstream(dir_ / "file") << "x";
  const VrwRun r =
      vrw("sweep " + write_spec("ok.json", render_spec()).string() + " --out " + (dir_ / "file" / "o").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not writable"), std::string::npos) << r.err;
}

// --executor parallel without GNU parallel on PATH: the joblist, one `vrw sweep --only ID` line
// per point; run by hand (here: sh) and gathered with --collect, it gives the local executor's CSV.
TEST_F(Sweep, ParallelJoblistGivesTheLocalResults) {
  const fs::path spec = write_spec("s.json", render_spec());
  const fs::path local = dir_ / "local", par = dir_ / "par";
  ASSERT_EQ(vrw("sweep " + spec.string() + " --out " + local.string() + " -q").code, 0);
  VrwRun r = vrw("sweep " + spec.string() + " --out " + par.string() + " --executor parallel", "PATH=/nonexistent ");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("GNU parallel is not installed"), std::string::npos) << r.out;
  const std::string list = slurp(par / "joblist.txt");
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), 4);
  for (const auto& p : dry_run(spec)) EXPECT_NE(list.find("--only " + p["id"].get<std::string>()), std::string::npos);
  EXPECT_FALSE(fs::exists(par / "points" / dry_run(spec)[0]["id"].get<std::string>() / "result.json"));
  ASSERT_EQ(std::system(("sh " + (par / "joblist.txt").string()).c_str()), 0);
  r = vrw("sweep " + spec.string() + " --out " + par.string() + " --collect");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 points: 0 run"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(par / "results.csv"), slurp(local / "results.csv"));
}

// --executor slurm against a stand-in sbatch on PATH that records its arguments and runs the
// array's tasks one after the other (the real cluster: tests/sweep/cluster_slurm.sh, label
// cluster). The batch script is a job array of the points not done, --jobs of them at once.
TEST_F(Sweep, SlurmJobArrayGivesTheLocalResults) {
  const fs::path spec = write_spec("s.json", render_spec());
  const fs::path local = dir_ / "local", sl = dir_ / "slurm", bin = dir_ / "bin";
  ASSERT_EQ(vrw("sweep " + spec.string() + " --out " + local.string() + " -q").code, 0);
  fs::create_directories(bin);
  std::ofstream(bin / "sbatch") << "#!/bin/sh\n"
                                   "echo \"$@\" >> " +
                                       (dir_ / "sbatch_args.txt").string() +
                                       "\n"
                                       "for s; do :; done\n"  // the last argument: the script
                                       "n=$(sed -n 's/^#SBATCH --array=0-\\([0-9]*\\).*/\\1/p' \"$s\")\n"
                                       "case \" $* \" in *' --wait '*) i=0; while [ $i -le $n ]; do\n"
                                       "  SLURM_ARRAY_TASK_ID=$i sh \"$s\" || true; i=$((i + 1)); done;; esac\n"
                                       "echo 4242\n";
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const std::string path = "PATH=" + bin.string() + ":$PATH ";
  // Without --wait: submitted, nothing gathered yet.
  VrwRun r = vrw("sweep " + spec.string() + " --out " + sl.string() + " --executor slurm --jobs 3", path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("submitted Slurm job 4242 (4 tasks)"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(sl / "slurm" / "job_id"), "4242\n");
  const std::string script = slurp(sl / "slurm" / "sweep.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=0-3%3\n"), std::string::npos) << script;
  EXPECT_NE(script.find("--only \"$id\""), std::string::npos) << script;
  const std::string ids = slurp(sl / "slurm" / "points.txt");
  for (const auto& p : dry_run(spec)) EXPECT_NE(ids.find(p["id"].get<std::string>() + "\n"), std::string::npos);
  EXPECT_EQ(slurp(sl / "results.csv").find(",ok,"), std::string::npos);
  // With --wait and an sbatch argument passed through: the tasks ran, the results are gathered.
  r = vrw("sweep " + spec.string() + " --out " + sl.string() + " --executor slurm --wait --sbatch=--partition=x", path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir_ / "sbatch_args.txt").find("--parsable --wait --partition=x " + (sl / "slurm").string()),
            std::string::npos)
      << slurp(dir_ / "sbatch_args.txt");
  EXPECT_EQ(slurp(sl / "results.csv"), slurp(local / "results.csv"));
  // Done points are not resubmitted.
  r = vrw("sweep " + spec.string() + " --out " + sl.string() + " --executor slurm", path);
  EXPECT_NE(r.out.find("4 points: 0 run, 4 skipped"), std::string::npos) << r.out;
  // sbatch refusing the job: one line with its error, nothing gathered as done.
  std::ofstream(bin / "sbatch") << "#!/bin/sh\necho 'sbatch: error: invalid partition specified: x' >&2\nexit 1\n";
  r = vrw("sweep " + spec.string() + " --out " + (dir_ / "s2").string() + " --executor slurm", path);
  EXPECT_EQ(r.code, 5);
  EXPECT_NE(r.err.find("sbatch refused the job array: sbatch: error: invalid partition"), std::string::npos) << r.err;
  // Slurm options without the Slurm executor are refused.
  r = vrw("sweep " + spec.string() + " --out " + (dir_ / "s3").string() + " --wait");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--wait and --sbatch go with --executor slurm"), std::string::npos) << r.err;
}

// The progress line appears on a terminal (util-linux's `script` gives the sweep one) and not
// otherwise (the other tests see an empty stderr); --quiet silences it.
TEST_F(Sweep, ProgressOnATerminalOnly) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no script(1) to make a terminal";
  const fs::path spec = write_spec("s.json", render_spec());
  const std::string sweep = kVrw + " sweep " + spec.string() + " --out " + (dir_ / "o").string();
  const std::string tty = (dir_ / "tty.txt").string();
  ASSERT_EQ(std::system(("script -qec '" + sweep + "' /dev/null >" + tty).c_str()), 0);
  EXPECT_NE(slurp(tty).find("sweep: 4/4 done, 0 failed, 0 running"), std::string::npos) << slurp(tty);
  ASSERT_EQ(std::system(("script -qec '" + sweep + " --force -q' /dev/null >" + tty).c_str()), 0);
  EXPECT_EQ(slurp(tty).find("done"), std::string::npos) << slurp(tty);
}

bool have_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

TEST_F(Sweep, PlotsAreValidPngAndSvg) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed (scripts/install-deps.sh)";
  json spec = render_spec();
  spec["plots"] = {{{"type", "line"}, {"x", "azimuth"}, {"y", "samples"}, {"series", "elevation"}, {"name", "line"}},
                   {{"type", "heatmap"}, {"x", "azimuth"}, {"y", "elevation"}, {"z", "samples"}, {"name", "heat"}}};
  spec["paper"] = {{0, 1000}, {30, 1200}};
  const fs::path out = dir_ / "out";
  const VrwRun r = vrw("sweep " + write_spec("s.json", spec).string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* name : {"line", "heat"}) {
    const std::string png = slurp(out / "plots" / (std::string(name) + ".png"));
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    EXPECT_NE(png.find("IEND"), std::string::npos) << name;
    const std::string svg = slurp(out / "plots" / (std::string(name) + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
  }
  // The paper's points are drawn: the legend names them.
  EXPECT_NE(slurp(out / "plots" / "line.svg").find("paper"), std::string::npos);
  // A plot of a column that does not exist: the results stand, one line says why.
  spec["plots"] = {{{"type", "line"}, {"x", "azimuth"}, {"y", "fps"}}};
  const VrwRun bad = vrw("sweep " + write_spec("b.json", spec).string() + " --out " + out.string());
  EXPECT_EQ(bad.code, 0);
  EXPECT_NE(bad.err.find("plots not drawn (plot.py: plot column \"fps\""), std::string::npos) << bad.err;
}

// vrw plot DIR -x -y [--series] and --type heatmap -z: any result column against one or two axes;
// the spec's paper points go on a line plot with the spec plot's x and y.
TEST_F(Sweep, PlotCommandDrawsAnyColumn) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed (scripts/install-deps.sh)";
  json spec = render_spec();
  spec["plots"] = {
      {{"type", "line"}, {"x", "azimuth"}, {"y", "rays"}, {"name", "spec_plot"}, {"paper_label", "Table 9"}}};
  spec["paper"] = {{0, 200}};
  const fs::path out = dir_ / "out";
  ASSERT_EQ(vrw("sweep " + write_spec("s.json", spec).string() + " --out " + out.string() + " --no-plots").code, 0);
  EXPECT_FALSE(fs::exists(out / "plots" / "spec_plot.png"));
  VrwRun r = vrw("plot " + out.string());  // the spec's plots
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "plots" / "spec_plot.svg"));
  r = vrw("plot " + out.string() + " -x elevation -y samples --series azimuth --name mine");
  ASSERT_EQ(r.code, 0) << r.err;
  r = vrw("plot " + out.string() + " --type heatmap -x azimuth -y elevation -z rays");
  ASSERT_EQ(r.code, 0) << r.err;
  r = vrw("plot " + out.string() + " -x azimuth -y rays --name with_paper");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"spec_plot", "mine", "rays_over_azimuth_elevation", "with_paper"}) {
    const std::string png = slurp(out / "plots" / (std::string(name) + ".png"));
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    EXPECT_NE(png.find("IEND"), std::string::npos) << name;
    const std::string svg = slurp(out / "plots" / (std::string(name) + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
  }
  EXPECT_NE(slurp(out / "plots" / "with_paper.svg").find("Table 9"), std::string::npos);
  EXPECT_EQ(slurp(out / "plots" / "mine.svg").find("Table 9"), std::string::npos);  // other axes: no paper
  r = vrw("plot " + out.string() + " -x azimuth -y fps");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("column \"fps\" is not in"), std::string::npos) << r.err;
  r = vrw("plot " + out.string() + " --type heatmap -x azimuth -y elevation");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs -z"), std::string::npos) << r.err;
}

// "golden": the golden caster renders each distinct set of the options it accepts once (the bus
// width is Cube-3's alone, so two points share one golden); the report puts model, golden and
// difference side by side. Bad golden specs are refused before anything runs.
TEST_F(Sweep, GoldenImagesAreSharedAndCompared) {
  json spec = {{"command", "cube3"},
               {"args", json::array({"gen:ml:16"})},
               {"options", {{"--size", "16x16"}, {"--check", true}}},
               {"axes", {{"--bus-width", {4, 8}}, {"--azimuth", {0, 30}}}},
               {"golden", {{"command", "hybrid"}, {"options", {{"--bit-accurate", true}}}}}};
  const fs::path out = dir_ / "out";
  VrwRun r = vrw("sweep " + write_spec("s.json", spec).string() + " --out " + out.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  size_t goldens = 0;
  for (const auto& e : fs::directory_iterator(out / "goldens"))
    goldens += e.path().extension() == ".png" && e.path().stem().string().find('_') == std::string::npos;
  EXPECT_EQ(goldens, 2u);  // one per azimuth
  std::stringstream rows(slurp(out / "results.jsonl"));
  std::set<std::string> used;
  for (std::string line; std::getline(rows, line);) used.insert(json::parse(line)["golden_image"].get<std::string>());
  EXPECT_EQ(used.size(), 2u);
  ASSERT_EQ(vrw("report " + out.string()).code, 0);
  const std::string html = slurp(out / "report.html");
  const std::regex triple("<div class=\"triple\">");
  EXPECT_EQ(std::distance(std::sregex_iterator(html.begin(), html.end(), triple), std::sregex_iterator()), 4);
  // Cube-3 is bit-exact against the bit-accurate hybrid: every difference image is empty.
  EXPECT_EQ(html.find("pixels, largest"), std::string::npos);
  EXPECT_NE(html.find("difference: none"), std::string::npos);
  for (const auto& e : fs::directory_iterator(out / "points")) EXPECT_TRUE(fs::exists(e.path() / "diff.png"));
  // Bad goldens: one line, exit 2.
  for (const auto& [golden, msg] : std::vector<std::pair<json, std::string>>{
           {{{"command", "nosuch"}}, "golden command \"nosuch\" is not a vrw caster"},
           {{{"command", "hybrid"}, {"options", {{"--bus-width", 4}}}}, "golden option --bus-width is not an option"},
           {{{"command", "hybrid"}, {"options", {{"-o", "x.png"}}}}, "golden option -o is set by the sweep"},
           {{{"options", json::object()}}, "\"golden\" must be an object with a \"command\""}}) {
    json bad = spec;
    bad["golden"] = golden;
    r = vrw("sweep " + write_spec("b.json", bad).string() + " --out " + (dir_ / "bad").string());
    EXPECT_EQ(r.code, 2) << golden.dump();
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad" / "points")) << golden.dump();
  }
}

TEST_F(Sweep, ReportImagesExist) {
  json spec = render_spec();
  spec["axes"] = {{"--azimuth", {0, 30}}, {"--step", {0.5, -1}}};  // one failing point per azimuth
  if (have_matplotlib()) spec["plots"] = {{{"type", "line"}, {"x", "azimuth"}, {"y", "samples"}, {"name", "s"}}};
  const fs::path out = dir_ / "out";
  ASSERT_EQ(vrw("sweep " + write_spec("s.json", spec).string() + " --out " + out.string()).code, 0);
  const VrwRun r = vrw("report " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = slurp(out / "report.html");
  ASSERT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing from the network
  const std::regex img("<img src=\"([^\"]+)\"");
  size_t n = 0, point_images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator(); ++it, ++n) {
    const std::string src = (*it)[1];
    EXPECT_TRUE(fs::is_regular_file(out / src)) << src;
    EXPECT_GT(fs::file_size(out / src), 0u) << src;
    point_images += src.rfind("points/", 0) == 0;
  }
  EXPECT_EQ(point_images, 2u);  // the two points that rendered
  EXPECT_EQ(n, point_images + (have_matplotlib() ? 1 : 0));
  // The results table: a row per point, the failing ones with their error line.
  const std::regex row("<tr class=\"(ok|failed|mismatch)\">");
  EXPECT_EQ(std::distance(std::sregex_iterator(html.begin(), html.end(), row), std::sregex_iterator()), 4);
  EXPECT_NE(html.find("step -1 must be"), std::string::npos);
  // Not a sweep folder: one line, exit 2.
  const VrwRun bad = vrw("report " + dir_.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("is not a sweep folder"), std::string::npos) << bad.err;
}

}  // namespace
