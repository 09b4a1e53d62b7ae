#!/usr/bin/env python3
"""Plots of a vrw sweep's results (issue 13), drawn with Debian's python3-matplotlib.

    plot.py RESULTS_CSV PLOTS_JSON OUT_DIR

PLOTS_JSON is {"plots": [...], "paper": [[x, y], ...]} as `vrw sweep` writes it from the spec.
Each plot writes OUT_DIR/<name>.png and OUT_DIR/<name>.svg:
  {"type": "line", "x": COL, "y": COL, "series": COL (optional: one line per value),
   "name": ..., "title": ..., "logx": bool, "logy": bool,
   "paper": [[x, y], ...] (optional; else the top-level "paper" is used), "paper_label": ...,
   "paper_x": X, "paper_x_label": ... (a vertical line: a value the paper names, no y),
   "where": {COL: VALUE, ...} (only rows with these values),
   "ratio": {"of": COL, "base": {COL: VALUE, ...}, "invert": bool} (y is COL over the base row's
            COL, per series; invert: base over row, e.g. a speed-up from frame times)}
  {"type": "heatmap", "x": COL, "y": COL, "z": COL, "name": ..., "title": ...}
Columns are the results.csv headers: axis names without their leading dashes and the spec's
fields. Rows whose status is not "ok" or whose value is empty are left out.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v


def label(v):
    f = num(v)
    if isinstance(f, float) and f.is_integer():
        return str(int(f))
    return str(v)


def sort_key(v):
    f = num(v)
    return (0, f, "") if isinstance(f, float) else (1, 0.0, str(v))


def save(fig, out_dir, name):
    # svg.hashsalt and a fixed date make the SVG the same from run to run.
    fig.savefig(os.path.join(out_dir, name + ".png"), dpi=100, metadata={"Software": None})
    fig.savefig(os.path.join(out_dir, name + ".svg"), metadata={"Date": None})
    plt.close(fig)


def cell_text(v):
    """A spec value as results.csv writes it (JSON booleans as true/false)."""
    return ("true" if v else "false") if isinstance(v, bool) else label(v)


def matches(r, where):
    return all(label(r.get(k, "")) == cell_text(v) for k, v in where.items())


def with_ratio(rows, p):
    """Adds column p["y"] = row[of] / base[of] (or inverted), the base row found in the same series."""
    q = p["ratio"]
    of, base, y, series = q["of"], q.get("base", {}), p["y"], p.get("series")
    bases = {r.get(series, "") if series else "": num(r.get(of)) for r in rows if matches(r, base)}
    out = []
    for r in rows:
        b, v = bases.get(r.get(series, "") if series else ""), num(r.get(of))
        if isinstance(b, float) and isinstance(v, float) and b != 0 and v != 0:
            out.append(dict(r, **{y: (b / v) if q.get("invert") else (v / b)}))
    return out


def write_paper_table(out_dir, p, pp, groups, series):
    """<name>.paper.json: the paper's points beside the simulated values at the same x (vrw report)."""
    sim = {g: {label(a): b for a, b in pts} for g, pts in groups.items()}
    rows = []
    for px, py in pp:
        rows.append({"x": px, "paper": py,
                     "simulated": {(f"{series}={label(g)}" if series else "simulated"): sim[g].get(label(px))
                                   for g in sorted(sim, key=sort_key)}})
    table = {"x": p["x"], "y": p["y"], "label": p.get("paper_label", "paper"), "rows": rows}
    with open(os.path.join(out_dir, p.get("name", f"{p['y']}_vs_{p['x']}") + ".paper.json"), "w") as f:
        json.dump(table, f, indent=1)


def line_plot(rows, p, paper, out_dir):
    x, y, series = p["x"], p["y"], p.get("series")
    if "ratio" in p:
        rows = with_ratio(rows, p)
    rows = [r for r in rows if matches(r, p.get("where", {}))]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    groups = {}
    for r in rows:
        if r.get(y, "") == "" or r.get(x, "") == "":
            continue
        groups.setdefault(r.get(series, "") if series else "", []).append((num(r[x]), num(r[y])))
    for g in sorted(groups, key=sort_key):
        pts = sorted(groups[g], key=lambda t: sort_key(t[0]))
        ax.plot([a for a, _ in pts], [b for _, b in pts], marker="o",
                label=f"{series}={label(g)}" if series else f"simulated {y}")
    pp = p.get("paper", paper)
    if pp:
        write_paper_table(out_dir, p, pp, groups, series)
        ax.plot([a for a, _ in pp], [b for _, b in pp], linestyle="none", marker="x", markersize=9,
                color="black", label=p.get("paper_label", "paper"))
    if "paper_x" in p:
        ax.axvline(p["paper_x"], color="black", linestyle="--", linewidth=1,
                   label=p.get("paper_x_label", "paper"))
    if p.get("logx"):
        ax.set_xscale("log", base=2)
    if p.get("logy"):
        ax.set_yscale("log")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(p.get("title", f"{y} vs {x}"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    save(fig, out_dir, p.get("name", f"{y}_vs_{x}"))


def heat_map(rows, p, out_dir):
    x, y, z = p["x"], p["y"], p["z"]
    cells = {(r[x], r[y]): num(r[z]) for r in rows if r.get(z, "") != ""}
    xs = sorted({k[0] for k in cells}, key=sort_key)
    ys = sorted({k[1] for k in cells}, key=sort_key)
    grid = [[cells.get((a, b), float("nan")) for a in xs] for b in ys]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(len(xs)), [label(v) for v in xs])
    ax.set_yticks(range(len(ys)), [label(v) for v in ys])
    for j, row in enumerate(grid):
        for i, v in enumerate(row):
            if isinstance(v, float) and v == v:
                ax.text(i, j, f"{v:.4g}", ha="center", va="center", fontsize=7, color="white")
    fig.colorbar(im, ax=ax, label=z)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(p.get("title", f"{z} over {x} x {y}"))
    fig.tight_layout()
    save(fig, out_dir, p.get("name", f"{z}_{x}_{y}"))


def main(argv):
    if len(argv) != 4:
        sys.exit("usage: plot.py RESULTS_CSV PLOTS_JSON OUT_DIR")
    with open(argv[1], newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("status", "ok") == "ok"]
    with open(argv[2]) as f:
        spec = json.load(f)
    os.makedirs(argv[3], exist_ok=True)
    plt.rcParams["svg.hashsalt"] = "vrw"
    columns = set(rows[0].keys()) if rows else set()
    for p in spec.get("plots", []):
        kind = p.get("type", "line")
        need = ["x", "y"] + (["z"] if kind == "heatmap" else []) + (["series"] if p.get("series") else [])
        for k in need:
            if k not in p:
                sys.exit(f"plot.py: a {kind} plot needs \"{k}\"")
            if columns and p[k] not in columns and not (k == "y" and "ratio" in p):
                sys.exit(f"plot.py: plot column \"{p[k]}\" is not in {argv[1]}")
        if kind == "line":
            line_plot(rows, p, spec.get("paper"), argv[3])
        elif kind == "heatmap":
            heat_map(rows, p, argv[3])
        else:
            sys.exit(f"plot.py: unknown plot type \"{kind}\" (line, heatmap)")


if __name__ == "__main__":
    main(sys.argv)
