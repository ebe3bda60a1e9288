#!/usr/bin/env python3
"""Prints the paper's WiFi tables from real runs of the `wisp` command.

    python3 bench/wifi_tables.py [--wisp build/wisp] [--quick]

1. RSSI threshold table (ILC F4, fixed split of config/wifi_ilc.yaml).
2. Long-term table: the map built from 1, 2, ... walks, saved and reloaded between runs.
3. Offline comparison: NN, WKNN, online path-loss tracking and the hybrid, fixed split and
   leave-one-walk-out (pooled over walks).
4. UJIIndoorLoc validation set: WKNN (training rows = radio map, config/wifi_uji.yaml),
   building and floor hit rates (weighted vote of the k neighbours) and the error in metres.
5. herolab: the AP estimate from each of Datasets 1-5 against (9, 0), fitted P(d0), eta, sigma.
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
    cmd = [wisp, "run", config, "--quiet", "--force", "--output", out, "--set", "outputs.plots=false"]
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


def fix_errors(path):
    """{truth position: fix error m} of the scans of an estimates file that got a fix."""
    out = {}
    with open(path) as f:
        head = f.readline().strip().split(",")
        for line in f:
            r = dict(zip(head, line.rstrip("\n").split(",")))
            if r["fix_x_m"] and r["truth_x_m"]:
                tx, ty = float(r["truth_x_m"]), float(r["truth_y_m"])
                out[(round(tx, 3), round(ty, 3))] = math.hypot(float(r["fix_x_m"]) - tx,
                                                               float(r["fix_y_m"]) - ty)
    return out


def long_term_table(wisp, tmp, walks):
    print("## 2. Long-term: one more mapping walk a run, map saved and reloaded "
          "(same held-out walks)\n")
    rows = []
    prev = None
    for k, w in enumerate(walks, 1):
        mapdir = os.path.join(tmp, f"map{k}")
        est = os.path.join(tmp, f"estimates{k}.csv")
        sets = [f"sources.0.map_walks=[{w}]", f"sensors.0.save_map={mapdir}",
                f"sensors.0.estimates_file={est}"]
        if prev:
            sets.append(f"sensors.0.load_map={prev}")
        s = wifi(run(wisp, "config/wifi_ilc.yaml", sets, os.path.join(tmp, f"run{k}")))
        prev = mapdir
        rows.append((k, w, s, fix_errors(est)))
    # The fixed scans grow with the map (37 of 97 after one walk): an RMSE over all fixes
    # compares different scans from run to run. The same-scans column keeps the scans fixed in
    # every run.
    common = set.intersection(*[set(r[3]) for r in rows])
    print(f"| runs (walk added) | APs | fixes/scans | tracking RMSE m (all fixes) | median m | "
          f"RMSE m, same {len(common)} scans every run | WKNN RMSE m (all scans) |")
    print("|---|---|---|---|---|---|---|")
    for k, w, s, e in rows:
        same = math.sqrt(sum(e[p] ** 2 for p in common) / len(common)) if common else None
        print(f"| {k} (walk {w}) | {int(s['aps'])} | {int(s['fixes'])}/{int(s['tracking_scans'])} | "
              f"{fmt(s.get('tracking_rmse_m'))} | {fmt(s.get('tracking_median_m'))} | "
              f"{fmt(same)} | {fmt(s.get('baselines.wknn_rmse_m'))} |")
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


def uji_labels(path):
    """(building, floor) of each data row of a UJIIndoorLoc CSV, in file order."""
    out = []
    with open(path) as f:
        head = f.readline().strip().split(",")
        ib, i_f = head.index("BUILDINGID"), head.index("FLOOR")
        for line in f:
            v = line.strip().split(",")
            if len(v) == len(head):
                out.append((int(float(v[ib])), int(float(v[i_f]))))
    return out


def uji_table(wisp, tmp):
    print("## 4. UJIIndoorLoc validation set: WKNN (k=3, 1/dis weights, 10 strongest APs), "
          "radio map = the training rows\n")
    data = os.path.join(ROOT, "..", "shared", "data", "wifi", "ujiindoorloc")
    train = uji_labels(os.path.join(data, "trainingData.csv"))
    labels = train + uji_labels(os.path.join(data, "validationData.csv"))
    est = os.path.join(tmp, "uji_estimates.csv")
    s = wifi(run(wisp, "config/wifi_uji.yaml", [f"sensors.0.estimates_file={est}"],
                 os.path.join(tmp, "uji")))
    n = hit_b = hit_bf = 0
    err_all, err_in = [], []
    with open(est) as f:
        head = f.readline().strip().split(",")
        for line in f:
            r = dict(zip(head, line.rstrip("\n").split(",")))
            n += 1
            if not r["wknn_x_m"] or not r["truth_x_m"]:
                continue
            truth = labels[int(round(float(r["t_s"])))]  # row r at r x period_s (1 s)
            votes = {}
            for t, w in zip(r["neighbour_t_s"].split(";"), r["neighbour_weight"].split(";")):
                lab = labels[int(round(float(t)))]
                votes[lab[0]] = votes.get(lab[0], 0) + float(w)
            b = max(votes, key=votes.get)
            fvotes = {}
            for t, w in zip(r["neighbour_t_s"].split(";"), r["neighbour_weight"].split(";")):
                lab = labels[int(round(float(t)))]
                if lab[0] == b:
                    fvotes[lab[1]] = fvotes.get(lab[1], 0) + float(w)
            fl = max(fvotes, key=fvotes.get)
            e = math.hypot(float(r["wknn_x_m"]) - float(r["truth_x_m"]),
                           float(r["wknn_y_m"]) - float(r["truth_y_m"]))
            err_all.append(e)
            if b == truth[0]:
                hit_b += 1
                if fl == truth[1]:
                    hit_bf += 1
                    err_in.append(e)

    def med(v):
        v = sorted(v)
        return None if not v else (v[len(v) // 2] if len(v) % 2 else
                                   0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2]))

    def mean(v):
        return sum(v) / len(v) if v else None

    print("| validation scans | building hit % | building+floor hit % | "
          "mean error m (right bldg+floor) | median m (right bldg+floor) | "
          "mean m (all) | median m (all) | path-loss tracking mean / median m |")
    print("|---|---|---|---|---|---|---|---|")
    print(f"| {n} | {fmt(100.0 * hit_b / n)} | {fmt(100.0 * hit_bf / n)} | {fmt(mean(err_in))} | "
          f"{fmt(med(err_in))} | {fmt(mean(err_all))} | {fmt(med(err_all))} | "
          f"{fmt(s.get('tracking_mean_m'))} / {fmt(s.get('tracking_median_m'))} |")
    print("\n(errors are 2-D, metres, WKNN position vs the validation row's position; "
          "'right bldg+floor' = the scans whose building and floor votes are both right.)\n")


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
        uji_table(a.wisp, tmp)
        herolab_table(a.wisp, tmp)


if __name__ == "__main__":
    main()
