#!/usr/bin/env python3
"""The error-against-time picture a user chooses from, drawn from the report's JSON.

    scripts/plot-error-time.py REPORT.json OUT.svg

Per scene one row of two panels, x = ms per frame (log scale):
  left:  error against ideal per-pixel Phong (model_max_abs_err, filled; and
         model_mean_abs_err, hollow, when the report has it) of flat, Gouraud,
         exact Phong and fast Phong at each tolerance, with the Pareto front
         of (ms, model_max_abs_err);
  right: the implementation's error against its own model (max_abs_err
         against the same-model reference).
Only the `default` rows of each mode and the `fast_tolerance=*` rows are
drawn. Labels are placed so that they overlap neither each other nor a mark.
Standard library only; the SVG is written by hand.
"""
import json
import math
import sys

MODE_COLOUR = {"flat": "#1f77b4", "gouraud": "#d62728", "phong": "#9467bd", "fast": "#2ca02c"}
PANEL_W, PANEL_H = 380, 240
LEFT, TOP, GAP, ROW_GAP = 64, 40, 90, 70
CHAR_W, CHAR_H = 5.6, 10


def esc(s):
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def label_of(row):
    if row["config"].startswith("fast_tolerance="):
        return "fast " + row["config"].split("=", 1)[1] + " LSB"
    return {"flat": "flat", "gouraud": "Gouraud", "phong": "exact Phong"}[row["mode"]]


def colour_of(row):
    return MODE_COLOUR["fast"] if row["config"].startswith("fast") else MODE_COLOUR[row["mode"]]


def log_axis(values, pad=0.15):
    lo, hi = min(values), max(values)
    llo, lhi = math.log10(lo), math.log10(hi)
    if lhi - llo < 0.3:
        mid = (llo + lhi) / 2
        llo, lhi = mid - 0.15, mid + 0.15
    span = lhi - llo
    return llo - pad * span, lhi + pad * span


def ticks(llo, lhi):
    out = []
    for e in range(math.floor(llo), math.ceil(lhi) + 1):
        for m in (1, 2, 5):
            v = m * 10.0 ** e
            if llo <= math.log10(v) <= lhi:
                out.append(v)
    return out


def fmt(v):
    return ("%g" % v) if v >= 0.01 else ("%.0e" % v)


class Placer:
    """Greedy label placement: the first candidate box clear of every box so far."""

    def __init__(self, x0, y0, x1, y1):
        self.boxes = []
        self.bounds = (x0, y0, x1, y1)

    def block(self, x, y, r=4):
        self.boxes.append((x - r, y - r, x + r, y + r))

    def place(self, x, y, text):
        w, h = len(text) * CHAR_W, CHAR_H
        cands = []
        for d in (6, 14, 24, 36, 50):
            cands += [(x + d, y - h / 2), (x - d - w, y - h / 2), (x - w / 2, y - d - h), (x - w / 2, y + d),
                      (x + d, y - d - h), (x - d - w, y - d - h), (x + d, y + d), (x - d - w, y + d)]
        bx0, by0, bx1, by1 = self.bounds
        for cx, cy in cands:
            box = (cx, cy, cx + w, cy + h)
            if box[0] < bx0 or box[2] > bx1 or box[1] < by0 or box[3] > by1:
                continue
            if all(box[2] <= b[0] or box[0] >= b[2] or box[3] <= b[1] or box[1] >= b[3] for b in self.boxes):
                self.boxes.append(box)
                return cx, cy, True
        cx, cy = cands[0]
        self.boxes.append((cx, cy, cx + w, cy + h))
        return cx, cy, False


def panel(out, rows, x0, y0, title, series, xr, front_key=None):
    """series: list of (key, filled) drawn per row; xr: (llo, lhi) of ms."""
    ys = [max(r[k], 1e-3) for r in rows for k, _ in series if r.get(k) is not None]
    yr = log_axis(ys)
    px = lambda v: x0 + (math.log10(v) - xr[0]) / (xr[1] - xr[0]) * PANEL_W
    py = lambda v: y0 + PANEL_H - (math.log10(max(v, 1e-3)) - yr[0]) / (yr[1] - yr[0]) * PANEL_H
    out.append('<rect x="%g" y="%g" width="%g" height="%g" fill="none" stroke="#333"/>' % (x0, y0, PANEL_W, PANEL_H))
    out.append('<text x="%g" y="%g" font-size="11" font-weight="bold">%s</text>' % (x0, y0 - 8, esc(title)))
    for v in ticks(*xr):
        x = px(v)
        out.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#e4e4e4"/>' % (x, y0, x, y0 + PANEL_H))
        out.append('<text x="%g" y="%g" text-anchor="middle" font-size="9">%s</text>' % (x, y0 + PANEL_H + 12, fmt(v)))
    for v in ticks(*yr):
        y = py(v)
        out.append('<line x1="%g" y1="%g" x2="%g" y2="%g" stroke="#e4e4e4"/>' % (x0, y, x0 + PANEL_W, y))
        out.append('<text x="%g" y="%g" text-anchor="end" font-size="9">%s</text>' % (x0 - 4, y + 3, fmt(v)))
    out.append('<text x="%g" y="%g" text-anchor="middle" font-size="10">ms per frame (rgb565, log)</text>'
               % (x0 + PANEL_W / 2, y0 + PANEL_H + 26))
    out.append('<text transform="translate(%g,%g) rotate(-90)" text-anchor="middle" font-size="10">LSB (log)</text>'
               % (x0 - 40, y0 + PANEL_H / 2))
    if front_key:
        pts = sorted(rows, key=lambda r: (r["ms_per_frame"], r[front_key]))
        best, poly = float("inf"), []
        for r in pts:
            e = max(r[front_key], 1e-3)
            if e < best:
                x = px(r["ms_per_frame"])
                if poly:
                    poly.append((x, py(best)))
                best = e
                poly.append((x, py(best)))
        if poly:
            poly.append((x0 + PANEL_W, poly[-1][1]))
            out.append('<polyline points="%s" fill="none" stroke="#999" stroke-dasharray="4 3"/>'
                       % " ".join("%g,%g" % p for p in poly))
    placer = Placer(x0 + 2, y0 + 2, x0 + PANEL_W - 2, y0 + PANEL_H - 2)
    marks = []
    for r in rows:
        for k, filled in series:
            if r.get(k) is None:
                continue
            x, y = px(r["ms_per_frame"]), py(r[k])
            placer.block(x, y)
            marks.append((r, k, filled, x, y))
    for r, k, filled, x, y in marks:
        c = colour_of(r)
        fill = c if filled else "white"
        out.append('<circle cx="%g" cy="%g" r="3.5" fill="%s" stroke="%s" stroke-width="1.5"><title>%s %s: %s = %g, %g ms</title></circle>'
                   % (x, y, fill, c, esc(r["mode"]), esc(r["config"]), k, r[k], r["ms_per_frame"]))
    for r, k, filled, x, y in marks:
        if not filled:
            continue
        lx, ly, _ = placer.place(x, y, label_of(r))
        out.append('<text x="%g" y="%g" font-size="9" fill="%s">%s</text>' % (lx, ly + CHAR_H - 2, colour_of(r), esc(label_of(r))))


def main():
    if len(sys.argv) != 3:
        sys.stderr.write("usage: plot-error-time.py REPORT.json OUT.svg\n")
        return 2
    with open(sys.argv[1]) as f:
        rows = json.load(f)["rows"]
    keep = [r for r in rows if r["config"] == "default" or r["config"].startswith("fast_tolerance=")]
    scenes = []
    for r in keep:
        if r["scene"] not in scenes:
            scenes.append(r["scene"])
    width = LEFT + 2 * PANEL_W + GAP + 40
    height = TOP + len(scenes) * (PANEL_H + ROW_GAP) + 40
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" font-family="sans-serif">'
           % (width, height, width, height), '<rect width="100%" height="100%" fill="white"/>']
    out.append('<text x="%g" y="20" font-size="13">Error against time per frame: filled = largest error, hollow = mean '
               'error (LSB, 8-bit); dashed = Pareto front</text>' % LEFT)
    for i, scene in enumerate(scenes):
        rs = [r for r in keep if r["scene"] == scene]
        xr = log_axis([r["ms_per_frame"] for r in rs])
        y0 = TOP + 20 + i * (PANEL_H + ROW_GAP)
        name = scene.rsplit("/", 1)[-1]
        series = [("model_max_abs_err", True)]
        if any("model_mean_abs_err" in r for r in rs):
            series.append(("model_mean_abs_err", False))
        panel(out, rs, LEFT, y0, name + ": against ideal per-pixel Phong", series, xr, "model_max_abs_err")
        own = [("max_abs_err", True)]
        if any("mean_abs_err" in r for r in rs):
            own.append(("mean_abs_err", False))
        panel(out, rs, LEFT + PANEL_W + GAP, y0, name + ": implementation against its own model", own, xr)
    out.append("</svg>")
    tmp = sys.argv[2] + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(out) + "\n")
    import os
    os.replace(tmp, sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
