#!/usr/bin/env python3
"""Prints the paper's WiFi tables from real runs of the `wisp` command.

    python3 bench/wifi_tables.py [--wisp build/wisp] [--quick]

1. RSSI threshold table (ILC F4, fixed split of config/wifi_ilc.yaml).
2. Long-term table: the map built from 1, 2, ... walks, saved and reloaded between runs.
3. Offline comparison: NN, WKNN, online path-loss tracking and the hybrid, fixed split and
   leave-one-walk-out (pooled over walks).
4. herolab: the AP estimate from each of Datasets 1-5 against (9, 0), fitted P(d0), eta, sigma.
(UJIIndoorLoc WKNN is not in this script yet.)
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TEST_WALKS = [0, 5, 10, 15, 20, 25]  # as config/wifi_ilc.yaml
MAP_WALKS = [i for i in range(26) if i not in TEST_WALKS]


def run(wisp, config, sets, out):
    cmd = [wisp, "run", config, "--quiet", "--output", out, "--set", "outputs.plots=false"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout}{r.stderr}")
    with open(os.path.join(out, "metrics.json")) as f:
        return json.load(f)


def wifi(m):
    return m["sensors"]["wifi_rssi"]


def fmt(v):
    return "-" if v is None else f"{v:.2f}"


def threshold_table(wisp, tmp):
    print("## 1. RSSI threshold (ILC F4, map 20 walks, track walks 0,5,10,15,20,25)\n")
    print("| beta (dBm) | APs kept | fixes/scans | RMSE m | median m | std m | min m | max m |")
    print("|---|---|---|---|---|---|---|---|")
    for beta in ["none", -90, -80, -70, -60, -50]:
        b = -200 if beta == "none" else beta
        s = wifi(run(wisp, "config/wifi_ilc.yaml", [f"sensors.0.rssi_threshold_dbm={b}"], tmp))
        print(f"| {beta} | {int(s['aps'])} | {int(s['fixes'])}/{int(s['tracking_scans'])} | "
              + " | ".join(fmt(s.get("tracking_" + k + "_m"))
                           for k in ["rmse", "median", "std", "min", "max"]) + " |")
    print()


def long_term_table(wisp, tmp, walks):
    print("## 2. Long-term: one more mapping walk a run, map saved and reloaded "
          "(same held-out walks)\n")
    print("| runs (walks mapped) | APs | fixes/scans | tracking RMSE m | median m | WKNN RMSE m |")
    print("|---|---|---|---|---|---|")
    prev = None
    for k, w in enumerate(walks, 1):
        mapdir = os.path.join(tmp, f"map{k}")
        sets = [f"sources.0.map_walks=[{w}]", f"sensors.0.save_map={mapdir}"]
        if prev:
            sets.append(f"sensors.0.load_map={prev}")
        s = wifi(run(wisp, "config/wifi_ilc.yaml", sets, os.path.join(tmp, f"run{k}")))
        prev = mapdir
        print(f"| {k} | {int(s['aps'])} | {int(s['fixes'])}/{int(s['tracking_scans'])} | "
              f"{fmt(s.get('tracking_rmse_m'))} | {fmt(s.get('tracking_median_m'))} | "
              f"{fmt(s.get('baselines.wknn_rmse_m'))} |")
    print()


def pooled(rows, key):
    n = sum(r.get(key + "_count", 0) for r in rows)
    if n == 0:
        return None
    return math.sqrt(sum(r.get(key + "_rmse_m", 0) ** 2 * r.get(key + "_count", 0)
                         for r in rows) / n)


def offline_table(wisp, tmp, loo):
    print("## 3. Offline comparison: fingerprints vs the online path-loss method\n")
    print("| split | NN RMSE m | WKNN RMSE m (k=3) | online RMSE m | hybrid RMSE m | online/WKNN |")
    print("|---|---|---|---|---|---|")
    splits = [("fixed (20 map / 6 test walks)", [[]])]
    if loo:
        splits.append(("leave-one-walk-out (26 runs, pooled)",
                       [[f"sources.0.leave_out={i}", "sources.0.test_walks=[]"]
                        for i in range(26)]))
    for name, runs in splits:
        rows = [wifi(run(wisp, "config/wifi_ilc.yaml", sets, tmp)) for sets in runs]
        nn, wk = pooled(rows, "baselines.nn"), pooled(rows, "baselines.wknn")
        on, hy = pooled(rows, "tracking"), pooled(rows, "baselines.hybrid")
        ratio = on / wk if on and wk else None
        print(f"| {name} | {fmt(nn)} | {fmt(wk)} | {fmt(on)} | {fmt(hy)} | {fmt(ratio)} |")
    print("\n(online and hybrid over the scans that got a fix; NN/WKNN over every held-out "
          "scan.)\n")


def herolab_table(wisp, tmp):
    print("## 5. herolab: the single AP (true (9, 0)) from each dataset, per antenna\n")
    print("| dataset | antenna | x m | y m | error m | P(d0) dBm | eta | sigma dB |")
    print("|---|---|---|---|---|---|---|---|")
    data = os.path.join(ROOT, "..", "shared", "data", "wifi", "herolab-robot")
    for d in range(1, 6):
        s = wifi(run(wisp, "config/wifi_herolab.yaml",
                     [f"sources.0.file={os.path.join(data, f'Dataset{d}.datalog')}"], tmp))
        for a in range(1, 6):
            k = f"ap.herolab:ant{a}."
            if k + "x_m" not in s:
                continue
            print(f"| {d} | {a} | {fmt(s[k + 'x_m'])} | {fmt(s[k + 'y_m'])} | "
                  f"{fmt(s[k + 'error_m'])} | {fmt(s[k + 'p0_dbm'])} | {fmt(s[k + 'eta'])} | "
                  f"{fmt(s[k + 'sigma_db'])} |")
        print(f"| {d} | mean | | | {fmt(s.get('ap_error_mean_m'))} | | | |")
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wisp", default=os.path.join(ROOT, "build", "wisp"))
    ap.add_argument("--quick", action="store_true", help="skip leave-one-walk-out")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        threshold_table(a.wisp, tmp)
        long_term_table(a.wisp, tmp, MAP_WALKS)
        offline_table(a.wisp, tmp, not a.quick)
        herolab_table(a.wisp, tmp)


if __name__ == "__main__":
    main()
