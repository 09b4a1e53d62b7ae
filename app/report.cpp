// vrw report DIR: one static HTML page (DIR/report.html, no network, relative links) for a sweep
// folder written by `vrw sweep`: the spec, the results table, the plots (DIR/plots/), the paper's
// points, and per point the images in its folder with its error line.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/registry.h"
#include "reference/error.h"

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
      ".plots img{max-width:45em;margin:4px}code{background:#f4f4f4}</style></head><body>\n";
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
  if (spec.contains("paper") && spec["paper"].is_array() && !spec["paper"].empty()) {
    h += "<h2>Paper's points</h2>\n<table id=\"paper\"><tr><th>x</th><th>y</th></tr>\n";
    for (const auto& pt : spec["paper"])
      if (pt.is_array() && pt.size() >= 2) h += "<tr><td>" + cell(pt[0]) + "</td><td>" + cell(pt[1]) + "</td></tr>\n";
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
  for (const auto& r : rows) {
    const std::string id = r.value("id", "");
    const fs::path pd = dir / "points" / id;
    std::string label;
    for (const auto& p : params) label += esc(p) + "=" + cell(r["params"].value(p, ojson())) + " ";
    h += "<div class=\"pt\" id=\"p" + esc(id) + "\"><b>" + esc(id) + "</b><br>" + label + "<br>\n";
    for (const auto& img : files_with(pd, {".png"}))
      h += "<figure style=\"display:inline-block;margin:2px\"><img src=\"" + rel(img) + "\" alt=\"" +
           esc(img.stem().string()) + "\"><figcaption>" + esc(img.stem().string()) + "</figcaption></figure>\n";
    for (const auto& f : files_with(pd, {".json", ".txt", ".vcd", ".fst", ".gtkw"}))
      h += "<a href=\"" + rel(f) + "\">" + esc(f.filename().string()) + "</a> ";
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
