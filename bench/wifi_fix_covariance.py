#!/usr/bin/env python3
"""The radio models side by side, and are their covariances right? Per floor, every fifth walk
held out (the others map; config/wifi_ilc.yaml, `--set sources.0.path=...`): the error of NN,
WKNN and each model's fix (RMSE, mean, median, p90, max): the log-distance cone, the cone with
the floor plan's walls (the floor's geojson_map.json), the GP radio map (model.kind gp, the
config's), and the GP on the walled cone (its wall loss estimated from the mapping readings,
model.estimate_wall_loss). For the fixes that carry a covariance, the fraction
of errors inside their 95 % ellipse (squared Mahalanobis distance <= 5.991) and the median of
that distance (1.39 for a right covariance), as given and with `tracking.calibrate` (estimated
by cross-validation over the mapping walks; the GP rows are always calibrated, as the config
runs them).

    /usr/bin/python3 bench/wifi_fix_covariance.py [--wisp build/wisp] [--floor DIR]... [--no-walls]
                                                  [--gp-walls]

The GP on the walled cone is left out unless --gp-walls (it adds about a third to the run
time: the GP tables and the per-cell wall losses are computed through the floor plan).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FLOORS = ["../shared/data/wifi/ilc-site2-F4/path_data_files",
          "../shared/data/wifi/ilc-site1-F2/path_data_files"]
CHI2_95 = 5.991


def rows_of(wisp, floor, tmp, calibrate, extra=()):
    est = os.path.join(tmp, "estimates.csv")
    cmd = [wisp, "run", "config/wifi_ilc.yaml", "--quiet", "--force", "--output", os.path.join(tmp, "out"),
           "--set", "outputs.plots=false", "--set", f"sources.0.path={floor}",
           "--set", "sources.0.test_walks=[]", "--set", "sources.0.test_every=5",
           "--set", f"sensors.0.estimates_file={est}",
           "--set", f"sensors.0.tracking.calibrate={'true' if calibrate else 'false'}"] + list(extra)
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout}{r.stderr}")
    with open(est) as f:
        head = f.readline().strip().split(",")
        return [dict(zip(head, line.rstrip("\n").split(","))) for line in f]


def quantile(v, q):
    v = sorted(v)
    if not v:
        return float("nan")
    i = q * (len(v) - 1)
    lo = int(i)
    return v[lo] + (i - lo) * (v[min(lo + 1, len(v) - 1)] - v[lo])


def summary(rows, key, cov):
    errs, d2 = [], []
    for r in rows:
        if not r.get(f"{key}_x_m") or not r.get("truth_x_m"):
            continue
        dx = float(r[f"{key}_x_m"]) - float(r["truth_x_m"])
        dy = float(r[f"{key}_y_m"]) - float(r["truth_y_m"])
        errs.append(math.hypot(dx, dy))
        if cov and r.get(f"{cov}_cov_xx_m2"):
            a, b, c = (float(r[f"{cov}_cov_{k}_m2"]) for k in ("xx", "xy", "yy"))
            det = a * c - b * b
            if det > 0:
                d2.append((c * dx * dx - 2 * b * dx * dy + a * dy * dy) / det)
    n = len(errs)
    rmse = math.sqrt(sum(e * e for e in errs) / n) if n else float("nan")
    inside = sum(1 for v in d2 if v <= CHI2_95) / len(d2) if d2 else float("nan")
    return (n, rmse, sum(errs) / n if n else float("nan"), quantile(errs, 0.5),
            quantile(errs, 0.9), max(errs) if errs else float("nan"), inside,
            quantile(d2, 0.5) if d2 else float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wisp", default=os.path.join(ROOT, "build", "wisp"))
    ap.add_argument("--floor", action="append", help="ILC path_data_files folder (repeatable)")
    ap.add_argument("--no-walls", action="store_true", help="skip the walled variants")
    ap.add_argument("--gp-walls", action="store_true", help="also the GP on the walled cone (slow)")
    a = ap.parse_args()
    print("| floor | estimator | scans | RMSE [m] | mean [m] | median [m] | p90 [m] | max [m] "
          "| inside 95 % ellipse | median d² (1.39 if right) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for floor in a.floor or FLOORS:
        if not os.path.isdir(os.path.join(ROOT, floor)):
            print(f"| {floor} | absent: skipped | | | | | | | | |")
            continue
        name = os.path.basename(os.path.dirname(os.path.normpath(floor)))
        cone = ["--set", "sensors.0.model.kind=log_distance"]
        plan = os.path.join(os.path.dirname(os.path.normpath(floor)), "geojson_map.json")
        walls = ["--set", f"sensors.0.model.floor_plan={plan}"]
        with_walls = not a.no_walls and os.path.exists(os.path.join(ROOT, plan))
        with tempfile.TemporaryDirectory() as tmp:
            rows = rows_of(a.wisp, floor, tmp, False, cone)
            calibrated = rows_of(a.wisp, floor, tmp, True, cone)
            gp = rows_of(a.wisp, floor, tmp, True)
            variants = [("NN", "nn", None, rows), ("WKNN", "wknn", "wknn", rows),
                        ("log-distance fix", "fix", "fix", rows),
                        ("WKNN, calibrated", "wknn", "wknn", calibrated),
                        ("log-distance fix, calibrated", "fix", "fix", calibrated)]
            if with_walls:
                variants.append(("log-distance + walls fix, calibrated", "fix", "fix",
                                 rows_of(a.wisp, floor, tmp, True, cone + walls)))
            variants.append(("GP fix, calibrated", "fix", "fix", gp))
            if with_walls and a.gp_walls:
                variants.append(("GP + walls fix, calibrated", "fix", "fix",
                                 rows_of(a.wisp, floor, tmp, True, walls)))
        for label, key, cov, rr in variants:
            n, rmse, mean, med, p90, mx, inside, d2 = summary(rr, key, cov)
            ins = "-" if math.isnan(inside) else f"{100 * inside:.0f} %"
            d2s = "-" if math.isnan(d2) else f"{d2:.1f}"
            print(f"| {name} | {label} | {n} | {rmse:.2f} | {mean:.2f} | {med:.2f} | {p90:.2f} "
                  f"| {mx:.2f} | {ins} | {d2s} |")


if __name__ == "__main__":
    main()
