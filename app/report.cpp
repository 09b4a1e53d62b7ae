// vrw report DIR: one static HTML page (DIR/report.html, no network, relative links) for a sweep
// folder written by `vrw sweep`: the spec, the results table, the plots (DIR/plots/), the paper's
// table beside the simulated one (plots/<name>.paper.json from scripts/plot.py), and per point the
// model's image, the golden's (when the spec names a golden) and their difference image
// (points/<id>/diff.png, written here), the stats as a table, the VCD with the model's GTKWave
// save file (copied beside the report), the error line.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "app/registry.h"
#include "reference/error.h"
#include "reference/image.h"

namespace vrw::report {
namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  return o;
}

std::string cell(const ojson& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return esc(v.get<std::string>());
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v.get<double>());
    return b;
  }
  return esc(v.dump());
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<fs::path> files_with(const fs::path& dir, const std::vector<std::string>& exts) {
  std::vector<fs::path> v;
  if (!fs::is_directory(dir)) return v;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && std::find(exts.begin(), exts.end(), e.path().extension().string()) != exts.end())
      v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// The stats as rows of JSON pointer and value: scalars, and short arrays of scalars in one cell.
void flatten(const ojson& j, const std::string& at, std::vector<std::pair<std::string, std::string>>* rows) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), at + "/" + it.key(), rows);
  } else if (j.is_array()) {
    bool scalars = j.size() <= 8;
    for (const auto& e : j) scalars = scalars && !e.is_structured();
    if (scalars) {
      rows->emplace_back(at, esc(j.dump()));
    } else if (j.size() <= 8) {
      for (size_t i = 0; i < j.size(); ++i) flatten(j[i], at + "/" + std::to_string(i), rows);
    } else {
      rows->emplace_back(at, "(" + std::to_string(j.size()) + " entries)");
    }
  } else {
    rows->emplace_back(at, cell(j));
  }
}

// |model - golden| per RGB channel, stretched so the largest difference is white (a bit-exact
// point is all black). Returns the caption, or "" when the images cannot be compared.
std::string difference_image(const fs::path& model, const fs::path& golden, const fs::path& out) {
  Image a, b;
  try {
    a = read_image(model.string());
    b = read_image(golden.string());
  } catch (const Error&) {
    return "";
  }
  if (a.width != b.width || a.height != b.height)
    return "sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
           std::to_string(b.width) + "x" + std::to_string(b.height);
  Image d(a.width, a.height);
  float peak = 0;
  long long differing = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4) {
    bool diff = false;
    for (int c = 0; c < 3; ++c) {
      // PNG values: compare the 8-bit codes, so the count is of pixels a viewer sees differ.
      const float e = std::fabs(float(to_u8(a.rgba[i + c])) - float(to_u8(b.rgba[i + c]))) / 255.0f;
      d.rgba[i + c] = e;
      peak = std::max(peak, e);
      diff = diff || e > 0;
    }
    d.rgba[i + 3] = 1;
    differing += diff;
  }
  if (peak > 0)
    for (size_t i = 0; i < d.rgba.size(); i += 4)
      for (int c = 0; c < 3; ++c) d.rgba[i + c] /= peak;
  write_image(d, out.string());
  char b2[160];
  if (differing == 0)
    std::snprintf(b2, sizeof b2, "difference: none (bit-exact at 8 bits)");
  else
    std::snprintf(b2, sizeof b2, "difference: %lld of %lld pixels, largest %d/255 (stretched to white)", differing,
                  (long long)a.width * a.height, int(std::lround(peak * 255)));
  return b2;
}

int run_report(const std::string& dir_arg, std::string out) {
  const fs::path dir = fs::absolute(dir_arg);
  if (!fs::exists(dir / "results.jsonl") || !fs::exists(dir / "sweep.json"))
    throw param_error("report: " + dir_arg + " is not a sweep folder (no results.jsonl and sweep.json)");
  ojson sweep, rows = ojson::array();
  try {
    sweep = ojson::parse(slurp(dir / "sweep.json"));
    std::stringstream ss(slurp(dir / "results.jsonl"));
    for (std::string line; std::getline(ss, line);)
      if (!line.empty()) rows.push_back(ojson::parse(line));
  } catch (const std::exception& e) {
    throw input_error((dir / "results.jsonl").string(), std::string("bad JSON: ") + e.what());
  }
  const ojson& spec = sweep["spec"];
  if (out.empty()) out = (dir / "report.html").string();
  const fs::path base = fs::absolute(out).parent_path();
  auto rel = [&](const fs::path& p) { return esc(fs::relative(p, base).generic_string()); };

  std::vector<std::string> params, fields;
  if (!rows.empty()) {
    for (auto it = rows[0]["params"].begin(); it != rows[0]["params"].end(); ++it) params.push_back(it.key());
    for (auto it = rows[0]["fields"].begin(); it != rows[0]["fields"].end(); ++it) fields.push_back(it.key());
  }
  size_t failed = 0;
  for (const auto& r : rows) failed += r.value("exit_code", -1) != 0;

  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>vrw sweep: " +
      esc(dir.filename().string()) +
      "</title>\n<style>body{font-family:sans-serif;margin:1.5em;max-width:80em}table{border-collapse:collapse}"
      "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}th{background:#eee}"
      "tr.failed td{background:#fdd}tr.mismatch td{background:#ffd}.pt{display:inline-block;margin:4px;"
      "vertical-align:top;border:1px solid #ccc;padding:4px}.pt img{image-rendering:pixelated;width:128px}"
      ".plots img{max-width:45em;margin:4px}code{background:#f4f4f4}figure{display:inline-block;margin:2px}"
      ".triple{display:flex;gap:4px}table.stats th{text-align:left;font-weight:normal}"
      "table.paper caption{text-align:left;font-weight:bold}</style></head><body>\n";
  h += "<h1>vrw sweep: " + esc(dir.filename().string()) + "</h1>\n";
  h += "<p>vrw " + esc(spec.value("command", "")) + ": " + std::to_string(sweep["points"].size()) + " points, " +
       std::to_string(rows.size()) + " with results, " + std::to_string(failed) + " failed.</p>\n";
  if (spec.contains("description")) h += "<p>" + esc(spec["description"].get<std::string>()) + "</p>\n";
  h += "<details><summary>Spec</summary><pre id=\"spec\">" + esc(spec.dump(2)) + "</pre></details>\n";

  const auto plots = files_with(dir / "plots", {".svg", ".png"});
  if (!plots.empty()) {
    h += "<h2>Plots</h2>\n<div class=\"plots\">\n";
    for (const auto& p : plots)
      if (p.extension() == ".png")  // the PNG shown, the SVG linked
      {
        fs::path svg = p;
        svg.replace_extension(".svg");
        h += "<figure><img src=\"" + rel(p) + "\" alt=\"" + esc(p.stem().string()) + "\"><figcaption>" +
             esc(p.stem().string()) + (fs::exists(svg) ? " (<a href=\"" + rel(svg) + "\">SVG</a>)" : "") +
             "</figcaption></figure>\n";
      }
    h += "</div>\n";
  }
  // The paper's tables beside the simulated values, as plot.py matched them on the plots' axes.
  const auto tables = files_with(dir / "plots", {".json"});
  bool heading = false;
  for (const auto& t : tables) {
    if (t.stem().extension() != ".paper") continue;
    ojson pt;
    try {
      pt = ojson::parse(slurp(t));
    } catch (const std::exception&) {
      continue;
    }
    if (!heading) h += "<h2>The paper against the simulation</h2>\n", heading = true;
    const std::string name = t.stem().stem().string();
    std::vector<std::string> sims;
    if (!pt["rows"].empty())
      for (auto it = pt["rows"][0]["simulated"].begin(); it != pt["rows"][0]["simulated"].end(); ++it)
        sims.push_back(it.key());
    h += "<table class=\"paper\" id=\"paper-" + esc(name) + "\"><caption>" + esc(pt.value("label", "paper")) + ": " +
         esc(pt.value("y", "")) + " against " + esc(pt.value("x", "")) + "</caption><tr><th>" + esc(pt.value("x", "")) +
         "</th><th>paper</th>";
    for (const auto& c : sims) h += "<th>" + esc(c) + "</th><th>off</th>";
    h += "</tr>\n";
    for (const auto& r : pt["rows"]) {
      h += "<tr><td>" + cell(r["x"]) + "</td><td>" + cell(r["paper"]) + "</td>";
      for (const auto& c : sims) {
        const ojson v = r["simulated"].value(c, ojson());
        std::string off;
        if (v.is_number() && r["paper"].is_number() && r["paper"].get<double>() != 0) {
          char b[32];
          std::snprintf(b, sizeof b, "%+.1f %%", (v.get<double>() / r["paper"].get<double>() - 1) * 100);
          off = b;
        }
        h += "<td>" + cell(v) + "</td><td>" + off + "</td>";
      }
      h += "</tr>\n";
    }
    h += "</table>\n";
  }

  h += "<h2>Results</h2>\n<table id=\"results\"><tr><th>id</th>";
  for (const auto& p : params) h += "<th>" + esc(p) + "</th>";
  h += "<th>status</th><th>exit</th>";
  for (const auto& f : fields) h += "<th>" + esc(f) + "</th>";
  h += "<th>error</th></tr>\n";
  for (const auto& r : rows) {
    const std::string id = r.value("id", "");
    h += "<tr class=\"" + esc(r.value("status", "")) + "\"><td><a href=\"#p" + esc(id) + "\">" + esc(id) + "</a></td>";
    for (const auto& p : params) h += "<td>" + cell(r["params"].value(p, ojson())) + "</td>";
    h += "<td>" + cell(r["status"]) + "</td><td>" + cell(r["exit_code"]) + "</td>";
    for (const auto& f : fields) h += "<td>" + cell(r["fields"].value(f, ojson())) + "</td>";
    h += "<td style=\"text-align:left\">" + cell(r["error"]) + "</td></tr>\n";
  }
  h += "</table>\n<h2>Points</h2>\n";
  // The model's GTKWave save file beside the report, for the points' VCDs.
  std::string gtkw;
  {
    const fs::path src = fs::path(VRW_SOURCE_DIR) / "models" / spec.value("command", "") / "waveforms" /
                         (spec.value("command", "") + ".gtkw");
    std::error_code ec;
    if (fs::exists(src) && fs::copy_file(src, base / src.filename(), fs::copy_options::overwrite_existing, ec))
      gtkw = src.filename().string();
    else if (fs::exists(base / src.filename()))
      gtkw = src.filename().string();
  }
  auto figure = [&](const fs::path& img, const std::string& caption, const std::string& cls) {
    return "<figure class=\"" + cls + "\"><img src=\"" + rel(img) + "\" alt=\"" + esc(caption) + "\"><figcaption>" +
           esc(caption) + "</figcaption></figure>\n";
  };
  for (const auto& r : rows) {
    const std::string id = r.value("id", "");
    const fs::path pd = dir / "points" / id;
    std::string label;
    for (const auto& p : params) label += esc(p) + "=" + cell(r["params"].value(p, ojson())) + " ";
    h += "<div class=\"pt\" id=\"p" + esc(id) + "\"><b>" + esc(id) + "</b><br>" + label + "<br>\n";
    std::set<fs::path> shown;
    const fs::path model = pd / "image.png";
    if (r.contains("golden_image") && fs::exists(model)) {
      const fs::path golden = dir / r["golden_image"].get<std::string>();
      h += "<div class=\"triple\">";
      h += figure(model, "model", "model");
      shown.insert(model);
      if (fs::exists(golden)) {
        h += figure(golden, "golden (vrw " + spec["golden"].value("command", "") + ")", "golden");
        const std::string caption = difference_image(model, golden, pd / "diff.png");
        if (fs::exists(pd / "diff.png") && !caption.empty())
          h += figure(pd / "diff.png", caption, "diff");
        else if (!caption.empty())
          h += "<p>" + esc(caption) + "</p>";
        shown.insert(pd / "diff.png");
      } else {
        h += "<p class=\"missing\">golden image not rendered (" +
             esc(fs::path(golden).replace_extension(".err").string()) + ")</p>";
      }
      h += "</div>\n";
    }
    for (const auto& img : files_with(pd, {".png"}))
      if (!shown.count(img)) h += figure(img, img.stem().string(), "other");
    for (const auto& f : files_with(pd, {".json", ".txt", ".vcd", ".fst", ".gtkw"}))
      h += "<a href=\"" + rel(f) + "\">" + esc(f.filename().string()) + "</a> ";
    for (const auto& f : files_with(pd, {".vcd", ".fst"}))
      if (!gtkw.empty())
        h += "<br>waveform: <a href=\"" + esc(gtkw) + "\">" + esc(gtkw) + "</a> (<code>gtkwave " + rel(f) + " " +
             esc(gtkw) + "</code>)";
    if (fs::exists(pd / "stats.json")) {
      std::vector<std::pair<std::string, std::string>> st;
      try {
        flatten(ojson::parse(slurp(pd / "stats.json")), "", &st);
      } catch (const std::exception&) {
      }
      h += "<details><summary>stats (" + std::to_string(st.size()) + ")</summary><table class=\"stats\">";
      for (const auto& [k, v] : st) h += "<tr><th>" + esc(k) + "</th><td>" + v + "</td></tr>";
      h += "</table></details>\n";
    }
    h += "</div>\n";
  }
  h += "</body></html>\n";
  std::ofstream f(out, std::ios::binary);
  f << h;
  if (!f) throw output_error(out, "cannot write");
  std::printf("wrote %s\n", out.c_str());
  return kExitOk;
}

void register_report(CLI::App& root, std::vector<cli::Command>& out) {
  auto dir = std::make_shared<std::string>();
  auto html = std::make_shared<std::string>();
  auto* s = root.add_subcommand("report", "Write a static HTML page for a sweep folder (DIR/report.html)");
  s->add_option("dir", *dir, "The sweep's output folder")->required();
  s->add_option("-o,--output", *html, "The HTML file (default: DIR/report.html)");
  out.push_back({s, [dir, html] { return run_report(*dir, *html); }});
}

}  // namespace
}  // namespace vrw::report

namespace vrw::cli {
using vrw::report::register_report;
VRW_REGISTER_COMMANDS(6, register_report)
}  // namespace vrw::cli
