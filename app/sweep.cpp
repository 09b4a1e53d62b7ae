// vrw sweep SPEC: expands a spec (app/sweep.h) and runs each point as a `vrw` child process
// (this binary, /proc/self/exe) in <out>/points/<id>/, resumably; gathers results.csv and
// results.jsonl; draws the spec's plots with scripts/plot.py. Executors: local (a worker pool of
// child processes), GNU parallel (a joblist of `vrw sweep SPEC --only ID` lines) and Slurm (a job
// array whose task i runs `vrw sweep SPEC --only <line i of slurm/points.txt>`). The cluster
// executors need a filesystem shared by every node (the output folder and this binary).
#include "app/sweep.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "app/registry.h"
#include "reference/error.h"

extern char** environ;

namespace vrw::sweep {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string option_name(const std::string& key) { return key.rfind("-", 0) == 0 ? key : "--" + key; }

static std::string column_name(const std::string& option) {
  size_t i = 0;
  while (i < option.size() && option[i] == '-') ++i;
  return option.substr(i);
}

// Numbers as the child's parser reads them: integers without a decimal point, others shortest.
static std::string value_text(const ojson& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::floor(d) == d && std::fabs(d) < 1e15) return std::to_string(static_cast<long long>(d));
    return v.dump();
  }
  return v.dump();
}

std::vector<std::string> option_args(const std::string& option, const ojson& value) {
  if (value.is_boolean()) return value.get<bool>() ? std::vector<std::string>{option} : std::vector<std::string>{};
  if (value.is_array()) {
    std::vector<std::string> a{option};
    for (const auto& e : value) a.push_back(value_text(e));
    return a;
  }
  if (value.is_null() || value.is_object()) throw param_error("sweep spec: option " + option + " has no usable value");
  return {option, value_text(value)};
}

std::vector<ojson> parse_range(const std::string& option, const std::string& range) {
  std::vector<std::string> part;
  std::stringstream ss(range);
  for (std::string s; std::getline(ss, s, '/');) part.push_back(s);
  auto bad = [&](const std::string& why) {
    return param_error("sweep spec: axis " + option + " range \"" + range + "\": " + why);
  };
  if (part.size() != 3) throw bad("expected from/to/step");
  double v[3];
  bool integral = true;
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    v[i] = std::strtod(part[i].c_str(), &end);
    if (part[i].empty() || *end != '\0' || !std::isfinite(v[i])) throw bad("\"" + part[i] + "\" is not a number");
    integral = integral && part[i].find_first_of(".eE") == std::string::npos;
  }
  if (v[2] == 0) throw bad("step is 0");
  const double n = std::floor((v[1] - v[0]) / v[2] + 1e-9);
  if (n < 0) throw bad("empty (step goes away from 'to')");
  if (n > 1e6) throw bad("too many values");
  std::vector<ojson> out;
  for (long long i = 0; i <= static_cast<long long>(n); ++i) {
    if (integral) {
      out.push_back(static_cast<long long>(std::llround(v[0] + double(i) * v[2])));
    } else {
      // Rounded to 12 significant digits so 0.1 steps print as 0.3, not 0.30000000000000004.
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.12g", v[0] + double(i) * v[2]);
      out.push_back(std::strtod(buf, nullptr));
    }
  }
  return out;
}

Spec Spec::parse(const ojson& j) {
  auto bad = [](const std::string& why) { return param_error("sweep spec: " + why); };
  if (!j.is_object()) throw bad("not a JSON object");
  static const std::set<std::string> known = {"command", "args",  "options", "axes",        "zip",
                                              "fields",  "plots", "paper",   "description", "golden"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) throw bad("unknown key \"" + it.key() + "\"");
  Spec s;
  if (!j.contains("command") || !j["command"].is_string()) throw bad("\"command\" (a vrw subcommand) is missing");
  s.command = j["command"].get<std::string>();
  if (j.contains("args")) {
    if (!j["args"].is_array()) throw bad("\"args\" must be a list");
    for (const auto& a : j["args"]) s.args.push_back(value_text(a));
  }
  if (j.contains("options")) {
    if (!j["options"].is_object()) throw bad("\"options\" must be an object");
    for (auto it = j["options"].begin(); it != j["options"].end(); ++it) {
      if (option_name(it.key()) == "--vcd") {
        if (!it.value().is_boolean()) throw bad("\"--vcd\" takes true (the sweep names each point's VCD)");
        s.vcd = it.value().get<bool>();
        continue;
      }
      s.options.emplace_back(option_name(it.key()), it.value());
    }
  }
  if (j.contains("golden")) {
    const auto& g = j["golden"];
    if (!g.is_object() || !g.contains("command") || !g["command"].is_string())
      throw bad("\"golden\" must be an object with a \"command\" (e.g. {\"command\": \"hybrid\"})");
    for (auto it = g.begin(); it != g.end(); ++it)
      if (it.key() != "command" && it.key() != "options") throw bad("unknown key \"golden." + it.key() + "\"");
    s.golden_command = g["command"].get<std::string>();
    if (g.contains("options")) {
      if (!g["options"].is_object()) throw bad("\"golden.options\" must be an object");
      for (auto it = g["options"].begin(); it != g["options"].end(); ++it)
        s.golden_options.emplace_back(option_name(it.key()), it.value());
    }
  }
  if (!j.contains("axes") || !j["axes"].is_object() || j["axes"].empty())
    throw bad("\"axes\" must be an object with at least one axis");
  std::set<std::string> seen;
  for (auto it = j["axes"].begin(); it != j["axes"].end(); ++it) {
    Axis a{option_name(it.key()), column_name(it.key()), {}};
    if (!seen.insert(a.option).second) throw bad("axis " + a.option + " given twice");
    for (const auto& o : s.options)
      if (o.first == a.option) throw bad("axis " + a.option + " is also a base option");
    if (it.value().is_string())
      a.values = parse_range(a.option, it.value().get<std::string>());
    else if (it.value().is_array())
      for (const auto& v : it.value()) a.values.push_back(v);
    else
      throw bad("axis " + a.option + " must be a list or a \"from/to/step\" range");
    if (a.values.empty()) throw bad("axis " + a.option + " is empty");
    s.axes.push_back(std::move(a));
  }
  if (j.contains("zip")) {
    if (!j["zip"].is_array()) throw bad("\"zip\" must be a list of lists of axes");
    std::set<std::string> zipped;
    for (const auto& g : j["zip"]) {
      if (!g.is_array() || g.size() < 2) throw bad("each \"zip\" group must list two or more axes");
      std::vector<std::string> group;
      size_t len = 0;
      for (const auto& n : g) {
        const std::string o = option_name(n.is_string() ? n.get<std::string>() : n.dump());
        const Axis* ax = nullptr;
        for (const auto& a : s.axes)
          if (a.option == o) ax = &a;
        if (!ax) throw bad("zip names " + o + ", which is not an axis");
        if (!zipped.insert(o).second) throw bad("axis " + o + " is in two zip groups");
        if (len && ax->values.size() != len)
          throw bad("zipped axes differ in length (" + o + " has " + std::to_string(ax->values.size()) + ")");
        len = ax->values.size();
        group.push_back(o);
      }
      s.zip.push_back(group);
    }
  }
  if (j.contains("fields")) {
    auto add = [&](const std::string& col, const ojson& p) {
      if (!p.is_string()) throw bad("field " + col + " must be a JSON pointer string");
      try {
        (void)nlohmann::json::json_pointer(p.get<std::string>());
      } catch (const std::exception&) {
        throw bad("field \"" + p.get<std::string>() + "\" is not a JSON pointer (e.g. /frame/frame_rate_hz)");
      }
      s.fields.emplace_back(col, p.get<std::string>());
    };
    if (j["fields"].is_object()) {
      for (auto it = j["fields"].begin(); it != j["fields"].end(); ++it) add(it.key(), it.value());
    } else if (j["fields"].is_array()) {
      for (const auto& p : j["fields"]) {
        std::string col = p.is_string() ? p.get<std::string>().substr(p.get<std::string>().empty() ? 0 : 1) : "";
        for (auto& c : col)
          if (c == '/') c = '.';
        add(col, p);
      }
    } else {
      throw bad("\"fields\" must be an object or a list of JSON pointers");
    }
  }
  if (j.contains("plots")) {
    if (!j["plots"].is_array()) throw bad("\"plots\" must be a list");
    s.plots = j["plots"];
  }
  if (j.contains("paper")) s.paper = j["paper"];
  return s;
}

static uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::vector<Point> Spec::expand() const {
  // Dimensions: each zip group, and each axis outside a group, at its first axis's position.
  std::vector<std::vector<const Axis*>> dims;
  std::set<std::string> placed;
  for (const auto& a : axes) {
    if (placed.count(a.option)) continue;
    std::vector<const Axis*> d{&a};
    for (const auto& g : zip)
      if (std::find(g.begin(), g.end(), a.option) != g.end())
        for (const auto& o : g)
          for (const auto& b : axes)
            if (b.option == o && &b != &a) d.push_back(&b);
    for (auto* x : d) placed.insert(x->option);
    dims.push_back(d);
  }
  std::vector<Point> points;
  std::vector<size_t> idx(dims.size(), 0);
  while (true) {
    Point p;
    p.params = ojson::object();
    nlohmann::json canon_opts = nlohmann::json::object();  // sorted keys: the id ignores spec order
    for (const auto& o : options) canon_opts[o.first] = o.second;
    std::vector<std::string> axis_args;
    for (const auto& a : axes) {
      size_t k = 0;
      for (size_t d = 0; d < dims.size(); ++d)
        for (auto* x : dims[d])
          if (x == &a) k = idx[d];
      p.params[a.column] = a.values[k];
      canon_opts[a.option] = a.values[k];
      auto v = option_args(a.option, a.values[k]);
      axis_args.insert(axis_args.end(), v.begin(), v.end());
    }
    p.args = args;
    for (const auto& o : options) {
      auto v = option_args(o.first, o.second);
      p.args.insert(p.args.end(), v.begin(), v.end());
    }
    p.args.insert(p.args.end(), axis_args.begin(), axis_args.end());
    const nlohmann::json canon = {{"command", command}, {"args", args}, {"options", canon_opts}};
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(canon.dump())));
    p.id = hex;
    points.push_back(std::move(p));
    // Odometer: the last dimension fastest.
    int d = int(dims.size()) - 1;
    for (; d >= 0; --d) {
      if (++idx[size_t(d)] < dims[size_t(d)][0]->values.size()) break;
      idx[size_t(d)] = 0;
    }
    if (d < 0) break;
  }
  return points;
}

namespace {

struct Options {
  std::string spec, out, executor = "local", only, sshlogin;
  std::vector<std::string> sbatch;  // extra sbatch arguments, passed through
  int jobs = 0;
  size_t max_points = 1000;
  bool yes = false, force = false, quiet = false, collect = false, dry_run = false, no_plots = false, wait = false;
};

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error(kExitInternal, "sweep: cannot read /proc/self/exe: " + ec.message());
  return p.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw output_error(tmp.string(), "cannot write");
  }
  fs::rename(tmp, p);
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=/.,:@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Starts argv with stdin from /dev/null and stdout/stderr to the given files; returns the pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& out, const std::string& err, bool search_path,
            const std::string& in = "/dev/null") {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, in.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  pid_t pid = -1;
  const int rc = search_path ? posix_spawnp(&pid, a[0], &fa, nullptr, a.data(), environ)
                             : posix_spawn(&pid, a[0], &fa, nullptr, a.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

bool on_path(const std::string& prog) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string d; std::getline(ss, d, ':');)
    if (!d.empty() && access((fs::path(d) / prog).c_str(), X_OK) == 0) return true;
  return false;
}

// The last non-empty line of a child's stderr: vrw prints its one error line last.
std::string last_line(const fs::path& p) {
  std::stringstream ss(slurp(p));
  std::string line, last;
  while (std::getline(ss, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    const size_t cr = line.rfind('\r');  // progress bars redraw with \r
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

class Sweep {
 public:
  Sweep(const Options& o, CLI::App& root) : o_(o), root_(root) {}
  int run();

 private:
  void validate_command();
  fs::path point_dir(const Point& p) const { return out_ / "points" / p.id; }
  std::vector<std::string> child_argv(const Point& p) const;
  std::vector<std::string> golden_args(const Point& p, fs::path* image) const;
  void record(const Point& p, int exit_code, double wall) const;
  // golden_for: the points whose golden image should exist (a resumed sweep may lack some).
  int run_local(const std::vector<const Point*>& todo, const std::vector<const Point*>& golden_for);
  int run_parallel(const std::vector<const Point*>& todo);
  int run_slurm(const std::vector<const Point*>& todo);
  std::string only_command(const std::string& id) const;
  void gather(size_t* failed) const;
  void plot() const;

  const Options& o_;
  CLI::App& root_;
  Spec spec_;
  ojson spec_json_;
  std::vector<Point> points_;
  fs::path out_;
  std::string exe_;
  bool has_output_ = false, has_stats_ = false, has_quiet_ = false;
  std::set<std::string> golden_accepts_;  // the spec's options and axes the golden command takes
};

void Sweep::validate_command() {
  if (spec_.command == "sweep" || spec_.command == "report" || spec_.command == "plot")
    throw param_error("sweep spec: command \"" + spec_.command + "\" cannot be swept");
  CLI::App* sub = nullptr;
  for (CLI::App* s : root_.get_subcommands([](CLI::App*) { return true; }))
    if (s->get_name() == spec_.command) sub = s;
  if (!sub) throw param_error("sweep spec: unknown subcommand \"" + spec_.command + "\" (see vrw --help)");
  // The sweep owns each point's outputs.
  static const std::set<std::string> owned = {"-o", "--output", "--stats", "-q", "--quiet"};
  auto accepts = [&](const std::string& opt) { return sub->get_option_no_throw(opt) != nullptr; };
  auto check = [&](const std::string& opt, const char* what) {
    if (owned.count(opt)) throw param_error("sweep spec: " + std::string(what) + " " + opt + " is set by the sweep");
    if (!accepts(opt))
      throw param_error("sweep spec: " + std::string(what) + " " + opt + " is not an option of vrw " + spec_.command +
                        " (see vrw " + spec_.command + " --help)");
  };
  for (const auto& opt : spec_.options) check(opt.first, "option");
  for (const auto& a : spec_.axes) check(a.option, "axis");
  has_output_ = accepts("--output");
  has_stats_ = accepts("--stats");
  has_quiet_ = accepts("--quiet");
  if (spec_.vcd && !accepts("--vcd"))
    throw param_error("sweep spec: vrw " + spec_.command + " writes no VCD (\"--vcd\": true)");
  if (spec_.golden_command.empty()) return;
  CLI::App* g = nullptr;
  for (CLI::App* s : root_.get_subcommands([](CLI::App*) { return true; }))
    if (s->get_name() == spec_.golden_command) g = s;
  if (!g || spec_.golden_command == "sweep" || spec_.golden_command == "report" || spec_.golden_command == "plot")
    throw param_error("sweep spec: golden command \"" + spec_.golden_command + "\" is not a vrw caster");
  if (!g->get_option_no_throw("--output"))
    throw param_error("sweep spec: golden command " + spec_.golden_command + " writes no image");
  for (const auto& opt : spec_.golden_options) {
    if (owned.count(opt.first)) throw param_error("sweep spec: golden option " + opt.first + " is set by the sweep");
    if (!g->get_option_no_throw(opt.first))
      throw param_error("sweep spec: golden option " + opt.first + " is not an option of vrw " + spec_.golden_command);
  }
  golden_accepts_.clear();
  for (const auto& o : spec_.options)
    if (g->get_option_no_throw(o.first)) golden_accepts_.insert(o.first);
  for (const auto& a : spec_.axes)
    if (g->get_option_no_throw(a.option)) golden_accepts_.insert(a.option);
}

// The golden caster's arguments for a point (after the subcommand name, without outputs) and the
// image they give, shared by every point with the same arguments (a bus width leaves it alone).
std::vector<std::string> Sweep::golden_args(const Point& p, fs::path* image) const {
  std::vector<std::string> a = spec_.args;
  nlohmann::json canon = nlohmann::json::object();
  auto add = [&](const std::string& opt, const ojson& v) {
    auto x = option_args(opt, v);
    a.insert(a.end(), x.begin(), x.end());
    canon[opt] = v;
  };
  for (const auto& o : spec_.options)
    if (golden_accepts_.count(o.first)) add(o.first, o.second);
  for (const auto& ax : spec_.axes)
    if (golden_accepts_.count(ax.option)) add(ax.option, p.params[ax.column]);
  for (const auto& o : spec_.golden_options) add(o.first, o.second);
  const nlohmann::json key = {{"command", spec_.golden_command}, {"args", spec_.args}, {"options", canon}};
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(key.dump())));
  *image = out_ / "goldens" / (std::string(hex) + ".png");
  return a;
}

std::vector<std::string> Sweep::child_argv(const Point& p) const {
  std::vector<std::string> a{exe_, spec_.command};
  a.insert(a.end(), p.args.begin(), p.args.end());
  const fs::path d = point_dir(p);
  if (has_output_) a.insert(a.end(), {"-o", (d / "image.png").string()});
  if (has_stats_) a.insert(a.end(), {"--stats", (d / "stats.json").string()});
  if (has_quiet_) a.push_back("-q");
  if (spec_.vcd) a.insert(a.end(), {"--vcd", (d / "trace.vcd").string()});
  return a;
}

// The point's result: its parameters, exit code, the stats fields, the error line.
void Sweep::record(const Point& p, int exit_code, double wall) const {
  const fs::path d = point_dir(p);
  ojson r = {{"id", p.id}, {"params", p.params}, {"exit_code", exit_code}};
  r["status"] = exit_code == 0 ? "ok" : exit_code == 1 ? "mismatch" : "failed";
  ojson f = ojson::object();
  nlohmann::json stats;
  bool have_stats = false;
  if (fs::exists(d / "stats.json")) {
    try {
      stats = nlohmann::json::parse(slurp(d / "stats.json"));
      have_stats = true;
    } catch (const std::exception&) {
    }
  }
  for (const auto& [col, ptr] : spec_.fields) {
    const nlohmann::json::json_pointer jp(ptr);
    f[col] = have_stats && stats.contains(jp) ? ojson::parse(stats[jp].dump()) : ojson();
  }
  r["fields"] = f;
  r["error"] = exit_code == 0 ? "" : last_line(d / "stderr.txt");
  if (!spec_.golden_command.empty()) {
    fs::path g;
    golden_args(p, &g);
    r["golden_image"] = fs::relative(g, out_).generic_string();
  }
  r["wall_seconds"] = std::round(wall * 1000) / 1000;
  write_atomic(d / "result.json", r.dump() + "\n");
}

int Sweep::run_local(const std::vector<const Point*>& todo, const std::vector<const Point*>& golden_for) {
  unsigned jobs = o_.jobs > 0 ? unsigned(o_.jobs) : std::max(1u, std::thread::hardware_concurrency());
  const bool tty = !o_.quiet && isatty(2);
  struct Running {
    const Point* p;  // nullptr: a golden image
    Clock::time_point start;
  };
  // The golden images these points need and do not have, each once; run after the points.
  std::vector<std::vector<std::string>> goldens;
  if (!spec_.golden_command.empty()) {
    std::set<fs::path> seen;
    for (const Point* p : golden_for) {
      fs::path img;
      std::vector<std::string> a = golden_args(*p, &img);
      if ((!o_.force && fs::exists(img)) || !seen.insert(img).second) continue;
      a.insert(a.begin(), {exe_, spec_.golden_command});
      a.insert(a.end(), {"-o", img.string(), "--stats", fs::path(img).replace_extension(".json").string(), "-q"});
      goldens.push_back(std::move(a));
    }
    if (!goldens.empty()) fs::create_directories(out_ / "goldens");
  }
  size_t next_golden = 0;
  std::map<pid_t, Running> running;
  size_t next = 0, done = 0, failed = 0;
  const auto t0 = Clock::now();
  auto progress = [&] {
    if (!tty) return;
    const double el = std::chrono::duration<double>(Clock::now() - t0).count();
    std::string eta = "--";
    if (done > 0) {
      const long s = std::lround(el / double(done) * double(todo.size() - done));
      char b[32];
      std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
      eta = b;
    }
    std::fprintf(stderr, "\rsweep: %zu/%zu done, %zu failed, %zu running, ETA %s   ", done, todo.size(), failed,
                 running.size(), eta.c_str());
    std::fflush(stderr);
  };
  while (next < todo.size() || next_golden < goldens.size() || !running.empty()) {
    while (next == todo.size() && next_golden < goldens.size() && running.size() < jobs) {
      const auto& a = goldens[next_golden++];
      const std::string log = fs::path(a[a.size() - 4]).replace_extension(".err").string();  // beside the image
      const pid_t pid = spawn(a, "/dev/null", log, false);
      if (pid >= 0) running[pid] = {nullptr, Clock::now()};
    }
    while (next < todo.size() && running.size() < jobs) {
      const Point* p = todo[next++];
      const fs::path d = point_dir(*p);
      fs::create_directories(d);
      for (const char* stale : {"result.json", "stats.json"}) fs::remove(d / stale);
      const pid_t pid = spawn(child_argv(*p), (d / "stdout.txt").string(), (d / "stderr.txt").string(), false);
      if (pid < 0) {
        std::ofstream(d / "stderr.txt") << "vrw sweep: could not start " << exe_ << "\n";
        record(*p, 127, 0);
        ++done, ++failed;
        continue;
      }
      running[pid] = {p, Clock::now()};
    }
    progress();
    if (running.empty()) continue;
    int st = 0;
    const pid_t pid = waitpid(-1, &st, 0);
    auto it = running.find(pid);
    if (it == running.end()) continue;
    if (!it->second.p) {  // a golden image: the report shows it, or says it is missing
      running.erase(it);
      continue;
    }
    const int code = exit_code_of(st);
    record(*it->second.p, code, std::chrono::duration<double>(Clock::now() - it->second.start).count());
    ++done;
    if (code != 0) ++failed;
    running.erase(it);
  }
  if (tty && !todo.empty()) {
    progress();  // the final count
    std::fprintf(stderr, "\n");
  }
  return int(failed);
}

// One point as a shell command line: the joblist's lines and the Slurm task's command.
std::string Sweep::only_command(const std::string& id) const {
  return shell_quote(exe_) + " sweep " + shell_quote(fs::absolute(o_.spec).string()) + " --out " +
         shell_quote(out_.string()) + " --only " + id + (o_.force ? " --force" : "") + " -q";
}

int Sweep::run_parallel(const std::vector<const Point*>& todo) {
  const fs::path list = out_ / "joblist.txt";
  std::string text;
  for (const Point* p : todo) {
    text += only_command(p->id) + "\n";
  }
  write_atomic(list, text);
  if (!on_path("parallel")) {
    if (!o_.quiet)
      std::printf(
          "sweep: GNU parallel is not installed; wrote %s (%zu jobs). Run it with\n"
          "  parallel --jobs N [--sshlogin HOSTS] < %s && %s sweep %s --out %s --collect\n",
          list.c_str(), todo.size(), list.c_str(), exe_.c_str(), o_.spec.c_str(), out_.c_str());
    return -1;
  }
  std::vector<std::string> argv{"parallel", "--will-cite"};
  if (o_.jobs > 0) argv.insert(argv.end(), {"--jobs", std::to_string(o_.jobs)});
  if (!o_.sshlogin.empty()) argv.insert(argv.end(), {"--sshlogin", o_.sshlogin});
  const pid_t pid = spawn(argv, (out_ / "parallel.out").string(), (out_ / "parallel.err").string(), true, list);
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) != pid) throw Error(kExitInternal, "sweep: could not run GNU parallel");
  return 0;
}

// Slurm: slurm/points.txt (the ids to run, one a line), slurm/sweep.sbatch (a job array of as many
// tasks, --jobs of them at once), submitted with `sbatch --parsable [--wait]`. Each task runs
// its point through `--only`, so a task's result is the local executor's. Returns -1 when the
// results are not in yet (no sbatch here, or submitted without --wait).
int Sweep::run_slurm(const std::vector<const Point*>& todo) {
  const fs::path dir = out_ / "slurm";
  fs::create_directories(dir);
  std::string ids;
  for (const Point* p : todo) ids += p->id + "\n";
  write_atomic(dir / "points.txt", ids);
  std::string array = "0-" + std::to_string(todo.size() - 1);
  if (o_.jobs > 0) array += "%" + std::to_string(o_.jobs);
  const std::string cmd = only_command("\"$id\"");  // ids go in unquoted: the shell expands "$id"
  std::string script = "#!/bin/sh\n# vrw sweep " + o_.spec + ": one array task per line of points.txt\n";
  script += "#SBATCH --job-name=vrw-sweep\n#SBATCH --array=" + array + "\n";
  script += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  script += "#SBATCH --output=" + (dir / "task_%A_%a.out").string() + "\n";
  script += "#SBATCH --error=" + (dir / "task_%A_%a.err").string() + "\n";
  script += "id=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " + shell_quote((dir / "points.txt").string()) + ")\n";
  script += "[ -n \"$id\" ] || { echo \"vrw sweep: no point for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2; }\n";
  script += "exec " + cmd + "\n";
  const fs::path batch = dir / "sweep.sbatch";
  write_atomic(batch, script);
  fs::permissions(batch, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  const std::string collect = exe_ + " sweep " + o_.spec + " --out " + out_.string() + " --collect";
  if (!on_path("sbatch")) {
    if (!o_.quiet)
      std::printf("sweep: sbatch is not installed; wrote %s (%zu tasks). Submit it with\n  sbatch %s && %s\n",
                  batch.c_str(), todo.size(), batch.c_str(), collect.c_str());
    return -1;
  }
  std::vector<std::string> argv{"sbatch", "--parsable"};
  if (o_.wait) argv.push_back("--wait");
  argv.insert(argv.end(), o_.sbatch.begin(), o_.sbatch.end());
  argv.push_back(batch.string());
  const pid_t pid = spawn(argv, (dir / "sbatch.out").string(), (dir / "sbatch.err").string(), true);
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) != pid) throw Error(kExitInternal, "sweep: could not run sbatch");
  std::string job = slurp(dir / "sbatch.out");
  job = job.substr(0, job.find_first_of(";\n"));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw Error(kExitInternal, "sweep: sbatch refused the job array: " + last_line(dir / "sbatch.err"));
  write_atomic(dir / "job_id", job + "\n");
  // With --wait, sbatch's exit code is the array's worst task: a failed point, recorded as such.
  if (o_.wait) return 0;
  if (!o_.quiet)
    std::printf("sweep: submitted Slurm job %s (%zu tasks); when done: %s\n", job.c_str(), todo.size(),
                collect.c_str());
  return -1;
}

std::string csv_cell(const ojson& v) {
  std::string s = v.is_null() ? "" : v.is_string() ? v.get<std::string>() : value_text(v);
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// results.csv and results.jsonl, in the spec's point order; points without a result are left out.
void Sweep::gather(size_t* failed) const {
  std::string csv = "id";
  for (const auto& a : spec_.axes) csv += "," + csv_cell(a.column);
  csv += ",status,exit_code";
  for (const auto& f : spec_.fields) csv += "," + csv_cell(f.first);
  csv += ",error\n";
  std::string jsonl;
  *failed = 0;
  for (const auto& p : points_) {
    const fs::path r = point_dir(p) / "result.json";
    if (!fs::exists(r)) continue;
    ojson j;
    try {
      j = ojson::parse(slurp(r));
    } catch (const std::exception&) {
      continue;
    }
    if (j.value("exit_code", -1) != 0) ++*failed;
    if (!spec_.golden_command.empty()) {  // also for results recorded before the spec named a golden
      fs::path g;
      golden_args(p, &g);
      j["golden_image"] = fs::relative(g, out_).generic_string();
    }
    jsonl += j.dump() + "\n";
    csv += csv_cell(j["id"]);
    for (const auto& a : spec_.axes) csv += "," + csv_cell(j["params"][a.column]);
    csv += "," + csv_cell(j["status"]) + "," + csv_cell(j["exit_code"]);
    for (const auto& f : spec_.fields) csv += "," + csv_cell(j["fields"].value(f.first, ojson()));
    csv += "," + csv_cell(j["error"]) + "\n";
  }
  write_atomic(out_ / "results.csv", csv);
  write_atomic(out_ / "results.jsonl", jsonl);
}

std::string plot_script() {
  if (const char* e = std::getenv("VRW_PLOT_SCRIPT")) return e;
  const fs::path beside = fs::path(self_exe()).parent_path() / "plot.py";
  if (fs::exists(beside)) return beside.string();
  return std::string(VRW_SOURCE_DIR) + "/scripts/plot.py";
}

// Runs scripts/plot.py on a sweep folder's results.csv and plots.json; returns "" or its error line.
std::string run_plot_script(const fs::path& dir, const fs::path& plots_json) {
  // Debian's python3 (python3-matplotlib) before whatever python3 is first on PATH.
  const char* py = std::getenv("VRW_PYTHON");
  const std::string python = py ? py : access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  const std::vector<std::string> argv{python, plot_script(), (dir / "results.csv").string(), plots_json.string(),
                                      (dir / "plots").string()};
  const pid_t pid = spawn(argv, (dir / "plot.out").string(), (dir / "plot.err").string(), true);
  int st = 0;
  if (pid < 0 || waitpid(pid, &st, 0) != pid) return "python3 not found";
  if (exit_code_of(st) != 0) {
    const std::string l = last_line(dir / "plot.err");
    return l.empty() ? "plot.py exited with " + std::to_string(exit_code_of(st)) : l;
  }
  return "";
}

void Sweep::plot() const {
  if (spec_.plots.empty() || o_.no_plots) return;
  write_atomic(out_ / "plots.json", ojson{{"plots", spec_.plots}, {"paper", spec_.paper}}.dump(2) + "\n");
  const std::string err = run_plot_script(out_, out_ / "plots.json");
  // Plots are an extra: the results stand without them.
  if (!err.empty()) std::fprintf(stderr, "vrw sweep: plots not drawn (%s)\n", err.c_str());
}

int Sweep::run() {
  {
    std::ifstream f(o_.spec);
    if (!f) throw param_error("sweep: cannot read spec " + o_.spec);
    try {
      spec_json_ = ojson::parse(slurp(o_.spec));
    } catch (const std::exception& e) {
      std::string w = e.what();
      throw param_error("sweep: " + o_.spec +
                        ": bad JSON: " + w.substr(w.find(']') == std::string::npos ? 0 : w.find(']') + 2));
    }
  }
  spec_ = Spec::parse(spec_json_);
  validate_command();
  if (o_.executor != "local" && o_.executor != "parallel" && o_.executor != "slurm")
    throw param_error("sweep: --executor " + o_.executor + " is not supported (local, parallel, slurm)");
  if (o_.executor != "slurm" && (o_.wait || !o_.sbatch.empty()))
    throw param_error("sweep: --wait and --sbatch go with --executor slurm");
  if (o_.executor != "parallel" && !o_.sshlogin.empty())
    throw param_error("sweep: --sshlogin goes with --executor parallel");
  points_ = spec_.expand();
  if (points_.size() > o_.max_points && !o_.yes)
    throw param_error("sweep: " + std::to_string(points_.size()) + " points exceed --max-points " +
                      std::to_string(o_.max_points) + " (pass --yes to run them)");
  out_ = fs::absolute(o_.out.empty() ? "sweep_" + fs::path(o_.spec).stem().string() : o_.out);
  exe_ = self_exe();
  if (o_.dry_run) {
    for (const auto& p : points_) {
      nlohmann::json argv = child_argv(p);
      argv.erase(argv.begin());
      std::cout << ojson{{"id", p.id}, {"params", p.params}, {"argv", ojson::parse(argv.dump())}}.dump() << "\n";
    }
    return kExitOk;
  }
  {
    std::error_code ec;
    fs::create_directories(out_ / "points", ec);
    const fs::path probe = out_ / (".write_probe." + std::to_string(getpid()));  // --only jobs run at once
    std::ofstream t(probe);
    if (ec || !t) throw param_error("sweep: output folder " + out_.string() + " is not writable");
    t.close();
    fs::remove(probe);
  }
  if (!o_.only.empty()) {
    for (const auto& p : points_)
      if (p.id == o_.only) {
        if (!o_.force && fs::exists(point_dir(p) / "result.json")) return kExitOk;
        return run_local({&p}, {&p}) == 0 ? kExitOk : kExitMismatch;
      }
    throw param_error("sweep: --only " + o_.only + " is not a point of " + o_.spec);
  }
  // The spec and its points, for --collect, vrw report and the reader.
  {
    ojson pts = ojson::array();
    for (const auto& p : points_) pts.push_back({{"id", p.id}, {"params", p.params}, {"args", p.args}});
    write_atomic(out_ / "sweep.json", ojson{{"spec", spec_json_}, {"points", pts}}.dump(2) + "\n");
  }
  std::vector<const Point*> todo;
  size_t skipped = 0;
  if (!o_.collect)
    for (const auto& p : points_) {
      if (!o_.force && fs::exists(point_dir(p) / "result.json"))
        ++skipped;
      else
        todo.push_back(&p);
    }
  bool waiting = false;
  if (o_.executor == "parallel" && !todo.empty())
    waiting = run_parallel(todo) < 0;
  else if (o_.executor == "slurm" && !todo.empty())
    waiting = run_slurm(todo) < 0;
  else if (!o_.collect) {
    std::vector<const Point*> all;
    for (const auto& p : points_) all.push_back(&p);
    run_local(todo, all);
  }
  size_t failed = 0;
  gather(&failed);
  if (!waiting) plot();
  if (!o_.quiet)
    std::printf("sweep: %zu points: %zu run, %zu skipped, %zu failed -> %s\n", points_.size(),
                waiting ? size_t(0) : todo.size(), o_.collect ? points_.size() : skipped, failed,
                (out_ / "results.csv").c_str());
  return kExitOk;
}

void register_sweep(CLI::App& root, std::vector<cli::Command>& out) {
  auto o = std::make_shared<Options>();
  auto* s =
      root.add_subcommand("sweep",
                          "Run a parameter sweep from a JSON spec: one vrw process per point in <out>/points/<id>/, "
                          "results in <out>/results.csv and results.jsonl, plots when the spec asks (see studies/)");
  s->add_option("spec", o->spec, "The sweep spec (JSON)")->required();
  s->add_option("--out", o->out, "Output folder (default: sweep_<spec name>)");
  s->add_option("-j,--jobs", o->jobs, "Points run at once (default: the number of cores)");
  s->add_option("--executor", o->executor,
                "local (child processes), parallel (a GNU parallel joblist) or slurm (an sbatch job array)")
      ->capture_default_str();
  s->add_flag("--wait", o->wait, "With --executor slurm: wait for the job array, then gather (else --collect later)");
  s->add_option("--sbatch", o->sbatch,
                "With --executor slurm: an extra sbatch argument, e.g. --sbatch=--partition=debug")
      ->allow_extra_args(false);
  s->add_option("--sshlogin", o->sshlogin, "With --executor parallel: passed to GNU parallel (shared filesystem)");
  s->add_option("--max-points", o->max_points, "Refuse larger sweeps without --yes")->capture_default_str();
  s->add_flag("--yes", o->yes, "Run more than --max-points points");
  s->add_flag("--force", o->force, "Rerun points that already have a result");
  s->add_flag("--collect", o->collect, "Run nothing: gather the results present and draw the plots");
  s->add_flag("--dry-run", o->dry_run, "Print each point's id, parameters and arguments (JSON lines); run nothing");
  s->add_flag("--no-plots", o->no_plots, "Do not draw the spec's plots");
  s->add_option("--only", o->only, "Run just this point id (the joblist's lines)");
  s->add_flag("-q,--quiet", o->quiet, "No progress or summary");
  out.push_back({s, [o, &root] { return Sweep(*o, root).run(); }});
}

// vrw plot DIR: the spec's plots again, or one plot of any results column against one axis (line)
// or two (heat map). The spec's paper points go on a line plot of the same x and y as a spec plot.
struct PlotOptions {
  std::string dir, type = "line", x, y, z, series, name, title;
  bool logx = false, logy = false;
};

int run_plot(const PlotOptions& o) {
  const fs::path dir = fs::absolute(o.dir);
  if (!fs::exists(dir / "results.csv") || !fs::exists(dir / "sweep.json"))
    throw param_error("plot: " + o.dir + " is not a sweep folder (no results.csv and sweep.json)");
  ojson spec;
  try {
    spec = ojson::parse(slurp(dir / "sweep.json")).at("spec");
  } catch (const std::exception&) {
    throw input_error((dir / "sweep.json").string(), "not a sweep.json written by vrw sweep");
  }
  ojson plots = spec.value("plots", ojson::array()), paper = spec.value("paper", ojson());
  if (!o.x.empty() || !o.y.empty()) {
    if (o.type != "line" && o.type != "heatmap") throw param_error("plot: --type " + o.type + " (line, heatmap)");
    if (o.x.empty() || o.y.empty()) throw param_error("plot: give both -x and -y");
    if (o.type == "heatmap" && o.z.empty()) throw param_error("plot: a heat map needs -z (the coloured column)");
    if (o.type == "line" && !o.z.empty()) throw param_error("plot: -z goes with --type heatmap");
    std::string header = slurp(dir / "results.csv");
    header = header.substr(0, header.find('\n'));
    std::set<std::string> cols;
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) cols.insert(c);
    for (const std::string* c : {&o.x, &o.y, &o.z, &o.series})
      if (!c->empty() && !cols.count(*c))
        throw param_error("plot: column \"" + *c + "\" is not in " + (dir / "results.csv").string() + " (" + header +
                          ")");
    ojson p = {{"type", o.type}, {"x", o.x}, {"y", o.y}};
    if (!o.z.empty()) p["z"] = o.z;
    if (!o.series.empty()) p["series"] = o.series;
    if (o.logx) p["logx"] = true;
    if (o.logy) p["logy"] = true;
    if (!o.title.empty()) p["title"] = o.title;
    p["name"] = o.name.empty() ? (o.type == "line" ? o.y + "_vs_" + o.x : o.z + "_over_" + o.x + "_" + o.y) : o.name;
    bool has_paper = false;
    for (const auto& sp : plots)
      if (sp.value("type", "line") == "line" && sp.value("x", "") == o.x && sp.value("y", "") == o.y) {
        has_paper = true;
        for (const char* k : {"paper", "paper_label", "paper_x", "paper_x_label", "ratio", "where"})
          if (sp.contains(k)) p[k] = sp[k];
      }
    if (!has_paper || o.type != "line") paper = ojson();
    plots = ojson::array({p});
  } else if (plots.empty()) {
    throw param_error("plot: the spec of " + o.dir + " has no plots; name one with -x and -y");
  }
  const fs::path pj = dir / "plot_request.json";
  write_atomic(pj, ojson{{"plots", plots}, {"paper", paper}}.dump(2) + "\n");
  const std::string err = run_plot_script(dir, pj);
  if (!err.empty()) throw Error(kExitOutput, "plot: " + err);
  for (const auto& p : plots) std::printf("wrote %s.png and .svg\n", (dir / "plots" / p.value("name", "plot")).c_str());
  return kExitOk;
}

void register_plot(CLI::App& root, std::vector<cli::Command>& out) {
  auto o = std::make_shared<PlotOptions>();
  auto* s = root.add_subcommand(
      "plot", "Draw PNG and SVG plots of a sweep folder's results (DIR/plots/): the spec's plots, or -x/-y one");
  s->add_option("dir", o->dir, "The sweep's output folder")->required();
  s->add_option("--type", o->type, "line or heatmap")->capture_default_str();
  s->add_option("-x", o->x, "Column on the x axis (an axis, e.g. bus-mhz)");
  s->add_option("-y", o->y, "Column on the y axis (a line plot's value, or a heat map's second axis)");
  s->add_option("-z", o->z, "With --type heatmap: the coloured column");
  s->add_option("--series", o->series, "Line plot: one line per value of this column");
  s->add_option("--name", o->name, "File name without extension (default from the columns)");
  s->add_option("--title", o->title, "Plot title");
  s->add_flag("--logx", o->logx, "Logarithmic x axis (base 2)");
  s->add_flag("--logy", o->logy, "Logarithmic y axis");
  out.push_back({s, [o] { return run_plot(*o); }});
}

}  // namespace

}  // namespace vrw::sweep

namespace vrw::cli {
using vrw::sweep::register_plot;
using vrw::sweep::register_sweep;
VRW_REGISTER_COMMANDS(5, register_sweep)
VRW_REGISTER_COMMANDS(6, register_plot)
}  // namespace vrw::cli
