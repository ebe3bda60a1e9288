#!/usr/bin/env python3
"""Plots of a particle-filter run (plugins/pf): the particle cloud over the floor plan at the
times of its cloud_file, and the error and the 95 % radius over time (Lim 2009, Fig. 23).

    /usr/bin/python3 bench/pf_plots.py --run OUT [--trace TRACE.csv] [--cloud CLOUD.csv]
                                        [--floor-plan WALLS.yaml|geojson_map.json]

OUT is the run's output folder (its groundtruth.tum scores the trace); writes OUT/pf_cloud.png
and OUT/pf_error_radius.png. The error at a trace time is the distance of the filter's mean to
the truth nearest in time (within 0.05 s).
"""
import argparse
import bisect
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_tum(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            out.append((float(v[0]), float(v[1]), float(v[2])))
    return out


def walls_of(path):
    """Wall segments [(x0, y0, x1, y1)] of a walls: YAML or an ILC geojson_map.json."""
    if not path:
        return []
    if path.endswith(".json") or path.endswith(".geojson"):
        g = json.load(open(path))
        info = json.load(open(os.path.join(os.path.dirname(path), "floor_info.json")))["map_info"]
        rings = []
        for f in g["features"]:
            geo = f["geometry"]
            polys = [geo["coordinates"]] if geo["type"] == "Polygon" else geo["coordinates"]
            for poly in polys:
                rings.extend(poly)
        xs = [p[0] for r in rings for p in r]
        ys = [p[1] for r in rings for p in r]
        sx = info["width"] / (max(xs) - min(xs))
        sy = info["height"] / (max(ys) - min(ys))
        segs = []
        for r in rings:
            pts = [((p[0] - min(xs)) * sx, (p[1] - min(ys)) * sy) for p in r]
            segs += [(*a, *b) for a, b in zip(pts, pts[1:])]
        return segs
    import yaml
    doc = yaml.safe_load(open(path))
    segs = []
    for w in doc.get("walls", []):
        pts = [tuple(p) for p in w["points"]]
        if w.get("closed"):
            pts.append(pts[0])
        segs += [(*a, *b) for a, b in zip(pts, pts[1:])]
    return segs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", required=True)
    ap.add_argument("--trace")
    ap.add_argument("--cloud")
    ap.add_argument("--floor-plan")
    a = ap.parse_args()
    truth = read_tum(os.path.join(a.run, "groundtruth.tum"))
    tt = [t for t, _, _ in truth]
    segs = walls_of(a.floor_plan)

    if a.trace:
        rows = list(csv.DictReader(open(a.trace)))
        ts, err, rad = [], [], []
        for r in rows:
            t = float(r["t_s"])
            i = bisect.bisect_left(tt, t)
            best = min((j for j in (i - 1, i) if 0 <= j < len(truth)),
                       key=lambda j: abs(tt[j] - t), default=None)
            if best is None or abs(tt[best] - t) > 0.05:
                continue
            ts.append(t - float(rows[0]["t_s"]))
            err.append(math.hypot(float(r["x_m"]) - truth[best][1], float(r["y_m"]) - truth[best][2]))
            rad.append(float(r["radius_m"]))
        fig, ax = plt.subplots(figsize=(9, 4))
        ax.plot(ts, err, label="error of the mean [m]")
        ax.plot(ts, rad, label="radius holding 95 % of the weight [m]")
        ax.set_xlabel("time since the first observation [s]")
        ax.set_ylabel("m")
        ax.set_yscale("log")
        ax.legend()
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(a.run, "pf_error_radius.png"), dpi=110)

    if a.cloud:
        by_t = {}
        for r in csv.DictReader(open(a.cloud)):
            by_t.setdefault(float(r["t_s"]), []).append((float(r["x_m"]), float(r["y_m"]),
                                                        float(r["weight"])))
        times = sorted(by_t)
        n = len(times)
        fig, axes = plt.subplots(1, max(n, 1), figsize=(5 * max(n, 1), 4), squeeze=False)
        for ax, t in zip(axes[0], times):
            for x0, y0, x1, y1 in segs:
                ax.plot([x0, x1], [y0, y1], color="0.3", lw=0.8)
            pts = by_t[t]
            wmax = max(w for _, _, w in pts) or 1.0
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=2,
                       c=[p[2] / wmax for p in pts], cmap="viridis")
            i = min(range(len(tt)), key=lambda j: abs(tt[j] - t)) if tt else None
            if i is not None:
                ax.plot(truth[i][1], truth[i][2], "r*", ms=12, label="truth")
            ax.set_title(f"t = {t:.1f} s")
            ax.set_aspect("equal")
        fig.tight_layout()
        fig.savefig(os.path.join(a.run, "pf_cloud.png"), dpi=110)


if __name__ == "__main__":
    main()
