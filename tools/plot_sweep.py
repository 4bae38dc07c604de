#!/usr/bin/env python3
"""Plots any sweep.csv: one column against another, one curve per series, Pareto front marked.

usage: tools/plot_sweep.py SWEEP_CSV --x COLUMN --y COLUMN [--series COLUMN[,COLUMN...]]
           [--log | --logx | --logy] [--pareto COLUMN:min|max,COLUMN:min|max]
           [--scatter] [--title T] [--xlabel L] [--ylabel L] --out FILE.png

A COLUMN is a column of sweep.csv (kpr, rays_per_second, scene.objects.generate.faces, ...) or
`stats:PATH`, a dotted key of each point's stats.json (stats:resources.full.rom_bits), read from
the sweep directory's points/<id>/. Rows with an empty x or y are left out. --pareto marks the
points no other point beats in both objectives (at least as good in both, better in one), each
minimised or maximised as written; when the objectives are the plot's x and y, the front is
also joined by a line. The front's rows are printed as CSV. docs/plotting.md.

As a module, plot() draws a figure from a configuration: tools/plot_paper.py, plot_numerics.py,
plot_stages.py and plot_rom.py are such configurations.
"""
import argparse
import csv
import json
import math
import sys
from collections import OrderedDict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


class PlotError(Exception):
    """Bad input: printed as `error: FILE: reason`, exit 2."""


def read_rows(path):
    """The rows of a sweep.csv as dicts; each knows its sweep directory (for stats: columns)."""
    path = Path(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise PlotError(f"{path}: cannot read ({e.strerror})")
    for r in rows:
        r["__dir__"] = path.parent
    return rows


def _stats_value(row, dotted):
    cache = row.setdefault("__stats__", {})
    if "json" not in cache:
        file = Path(row["__dir__"]) / "points" / row.get("point", "") / "stats.json"
        try:
            cache["json"] = json.loads(file.read_text())
        except (OSError, ValueError) as e:
            raise PlotError(f"{file}: cannot read the point's stats ({e})")
    v = cache["json"]
    for part in dotted.split("."):
        if not isinstance(v, dict) or part not in v:
            return None
        v = v[part]
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def number(row, column):
    """The row's value of `column` (a name, stats:PATH or a function of the row) as a float,
    None when empty."""
    if callable(column):
        return column(row)
    if column.startswith("stats:"):
        v = _stats_value(row, column[len("stats:"):])
        return None if v is None else float(v)
    text = row.get(column, "")
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        raise PlotError(f"{column}: '{text}' is not a number (point {row.get('point', '?')})")


def check_columns(rows, path, columns):
    """Every named column exists (stats: columns and functions are checked when read)."""
    if not rows:
        raise PlotError(f"{path}: no rows")
    for c in columns:
        if isinstance(c, str) and not c.startswith("stats:") and c not in rows[0]:
            known = ", ".join(k for k in rows[0] if not k.startswith("__"))
            raise PlotError(f"{path}: no column '{c}' (the columns: {known})")


def parse_objectives(text):
    """'area_um2:min,rays_per_second:max' -> [('area_um2', 'min'), ('rays_per_second', 'max')]."""
    out = []
    for part in text.split(","):
        column, sep, sense = part.rpartition(":")
        if not sep or sense not in ("min", "max") or not column:
            raise PlotError(f"--pareto {text}: write each objective as COLUMN:min or "
                            f"COLUMN:max, not '{part}'")
        out.append((column, sense))
    if len(out) < 2:
        raise PlotError(f"--pareto {text}: give at least two objectives")
    return out


def dominates(a, b, senses):
    """a is at least as good as b in every objective and better in one."""
    better = False
    for x, y, sense in zip(a, b, senses):
        if sense == "max":
            x, y = -x, -y
        if x > y:
            return False
        better = better or x < y
    return better


def pareto(items, objectives, value=number):
    """The items no other item dominates, in their order. objectives: [(column, 'min'|'max')].
    Items with an objective missing (None) are on no front."""
    senses = [s for _, s in objectives]
    scored = []
    for it in items:
        v = [value(it, c) for c, _ in objectives]
        if all(x is not None and not math.isnan(x) for x in v):
            scored.append((it, v))
    return [it for it, v in scored if not any(dominates(w, v, senses) for _, w in scored)]


def group(rows, series, sort=None):
    """{series label: rows} in `sort` order of the labels (default: numeric when every label
    is a number, else text). series: a column, a list of columns (labels are tuples) or None."""
    out = OrderedDict()
    for r in rows:
        out.setdefault(_key(r, series), []).append(r)
    keys = list(out)
    if sort is not None:
        keys.sort(key=sort)
    elif all(isinstance(k, str) for k in keys):
        try:
            keys.sort(key=float)
        except ValueError:
            keys.sort()
    else:
        keys.sort()
    return OrderedDict((k, out[k]) for k in keys)


def _key(row, series):
    if series is None:
        return ""
    if isinstance(series, str):
        return row.get(series, "")
    return tuple(row.get(s, "") for s in series)


def plot(rows, out, x, y, series=None, sort=None, label=None, style="o-", scatter=False,
         logx=False, logy=False, xbase=10, ybase=10, xlabel=None, ylabel=None, title=None,
         figsize=(7, 5), grid="major", legend=None, legend_title=None, legend_fontsize=None,
         markersize=None, marker_by=None, fill_by=None, color_by=None, linestyle_by=None,
         size=40, annotate=None, per_series=None, extra=None, proxies=None, ylim=None,
         front=None, front_filter=None, front_line=None, front_style=None,
         front_marks=True):
    """Draws one figure into `out` (PNG, 120 dpi) and returns the Pareto front (or None).

    x, y: columns (see number()); rows with either empty are left out. series/sort/label: one
    curve per value of `series` (label(key) names it). scatter: markers only, each point styled
    by marker_by/fill_by/color_by ((column, {value: style}, default)) and labelled with
    annotate(row). per_series(ax, key, points, colour): draws more for each curve (points: its
    (x, y) sorted by x). extra(ax): draws more at the end. proxies: [(kwargs for ax.scatter)]
    legend entries. front: [(column, 'min'|'max'), ...]: the front of the points that pass
    front_filter(row) (default all), ringed (front_marks) and, with front_line, joined in its
    (x, y) with that style."""
    fig, ax = plt.subplots(figsize=figsize)
    points = [(number(r, x), number(r, y), r) for r in rows]
    points = [p for p in points if p[0] is not None and p[1] is not None]
    if scatter:
        # With a series, each of its values has a colour (and a legend entry).
        colours = {k: f"C{i % 10}" for i, k in enumerate(group([p[2] for p in points], series))}
        for px, py, r in points:
            style_kw = {"s": size}
            marker = _lookup(marker_by, r)
            if marker is not None:
                style_kw["marker"] = marker
            colour = _lookup(color_by, r) or (colours[_key(r, series)] if series else "C0")
            filled = fill_by is None or _lookup(fill_by, r)
            if fill_by is None:
                style_kw["color"] = colour
            else:
                style_kw["facecolors"] = colour if filled else "none"
                style_kw["edgecolors"] = colour
            ax.scatter(px, py, **style_kw)
            if annotate:
                ax.annotate(annotate(r), (px, py), fontsize=6, xytext=(4, 2),
                            textcoords="offset points")
        if series:
            for k, colour in colours.items():
                ax.scatter([], [], color=colour, label=label(k) if label else str(k))
    else:
        grouped = group([p[2] for p in points], series, sort)
        for key, members in grouped.items():
            pts = sorted((number(r, x), number(r, y)) for r in members)
            kw = {}
            if label is not None:
                kw["label"] = label(key)
            if markersize is not None:
                kw["markersize"] = markersize
            line_style = _lookup(linestyle_by, members[0]) if linestyle_by else style
            if color_by is not None:
                kw["color"] = _lookup(color_by, members[0])
            if linestyle_by is not None:
                kw["marker"] = "o"
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], line_style, **kw)
            if per_series:
                per_series(ax, key, pts, line.get_color())
    on_front = None
    if front:
        on_front = pareto([p[2] for p in points if front_filter is None or front_filter(p[2])],
                          front)
        if front_line:
            fx, fy = front[0][0], front[1][0]
            line_pts = sorted((number(r, fx), number(r, fy)) for r in on_front)
            ax.plot([p[0] for p in line_pts], [p[1] for p in line_pts], front_line,
                    **(front_style or {}))
        if front_marks:
            ax.scatter([number(r, x) for r in on_front], [number(r, y) for r in on_front],
                       s=size * 3, facecolors="none", edgecolors="C3", linewidths=1.5,
                       label=None if front_line else "Pareto front", zorder=3)
    for kw in proxies or []:
        ax.scatter([], [], **kw)
    if extra:
        extra(ax)
    if logx:
        ax.set_xscale("log", base=xbase) if xbase != 10 else ax.set_xscale("log")
    if logy:
        ax.set_yscale("log", base=ybase) if ybase != 10 else ax.set_yscale("log")
    ax.set_xlabel(xlabel or _name(x))
    ax.set_ylabel(ylabel or _name(y))
    if title:
        ax.set_title(title)
    if ylim:
        ax.set_ylim(*ylim)
    if grid == "both":
        ax.grid(True, which="both", alpha=0.3)
    elif grid:
        ax.grid(True, alpha=0.3)
    if legend:
        kw = {}
        if legend_title:
            kw["title"] = legend_title
        if legend_fontsize:
            kw["fontsize"] = legend_fontsize
        ax.legend(**kw)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return on_front


def _lookup(by, row):
    if by is None:
        return None
    column, table, *default = by
    return table.get(row.get(column, ""), default[0] if default else None)


def _name(column):
    return column if isinstance(column, str) else ""


def markdown_table(items, columns):
    """A Markdown table: columns [(header, function of an item -> text)]."""
    lines = ["| " + " | ".join(h for h, _ in columns) + " |",
             "|" + "---|" * len(columns)]
    for it in items:
        lines.append("| " + " | ".join(f(it) for _, f in columns) + " |")
    return "\n".join(lines)


def front_csv(rows, front_rows, stream):
    """The front's rows as CSV (sweep.csv's columns)."""
    columns = [k for k in rows[0] if not k.startswith("__")]
    w = csv.writer(stream, lineterminator="\n")
    w.writerow(columns)
    for r in front_rows:
        w.writerow([r.get(c, "") for c in columns])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_csv")
    ap.add_argument("--x", required=True, help="the x column")
    ap.add_argument("--y", required=True, help="the y column")
    ap.add_argument("--series", help="one curve per value of this column (or columns, a,b)")
    ap.add_argument("--log", action="store_true", help="both axes logarithmic")
    ap.add_argument("--logx", action="store_true", help="x logarithmic")
    ap.add_argument("--logy", action="store_true", help="y logarithmic")
    ap.add_argument("--pareto", help="mark the front of two objectives: COLUMN:min,COLUMN:max")
    ap.add_argument("--scatter", action="store_true", help="points only, no lines")
    ap.add_argument("--title")
    ap.add_argument("--xlabel")
    ap.add_argument("--ylabel")
    ap.add_argument("--out", required=True, help="the PNG to write")
    a = ap.parse_args(argv)
    try:
        rows = read_rows(a.sweep_csv)
        series = a.series.split(",") if a.series and "," in a.series else a.series
        objectives = parse_objectives(a.pareto) if a.pareto else None
        named = [a.x, a.y] + ([series] if isinstance(series, str) else series or [])
        check_columns(rows, a.sweep_csv, named + [c for c, _ in objectives or []])
        label = None
        if series:
            name = a.series
            label = (lambda k: f"{name} = {k}") if isinstance(series, str) else \
                (lambda k: ", ".join(f"{n} = {v}" for n, v in zip(series, k)))
        joined = objectives and [c for c, _ in objectives] == [a.x, a.y]
        front = plot(rows, a.out, a.x, a.y, series=series, label=label, scatter=a.scatter,
                     logx=a.log or a.logx, logy=a.log or a.logy, xlabel=a.xlabel,
                     ylabel=a.ylabel, title=a.title, legend=bool(series) or bool(objectives),
                     grid="both" if a.log else "major", front=objectives,
                     front_line="-" if joined else None,
                     front_style={"color": "C3", "linewidth": 1.2, "label": "Pareto front",
                                  "zorder": 3} if joined else None)
    except PlotError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if front is not None:
        front_csv(rows, front, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
