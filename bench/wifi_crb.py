#!/usr/bin/env python3
"""WiFi-only tracking on the simulator against its noise floor: the Cramér–Rao bound of a
position from one scan, for the simulator's radio model and AP layout, vs wifi_rssi's
single-scan tracking with the simulator's true AP map loaded (no mapping error), with the
plain log-distance model and with the building's walls modelled (model.floor_plan), and
tracking on the map built online (WiFi SLAM with wheel odometry; each scan is tracked before
it joins the map).

  /usr/bin/python3 bench/wifi_crb.py [--wisp build/wisp] [--out out/wifi_crb] [--laps 2]
                                      [--seeds 1,2,3] [--threshold -75]

The bound: per scan, readings >= threshold; the mean P = P0 - 10 η log10(d) - walls has
gradient -10 η / ln 10 · (p - a) / d² in the receiver position p (d in 3-D, APs 2.5 m up,
antenna 0.5 m; a wall's loss is a step, no gradient); the Fisher information is Σ g gᵀ / σ²
with σ² = noise² + shadowing² of the source's config; CRB = sqrt(mean over scans of
trace(J⁻¹)). Shadowing counts as independent per reading (its spatial correlation is left
out), so the bound is that of an estimator that knows the walls but not the shadowing field."""
import argparse
import collections
import csv
import json
import math
import os
import subprocess

import numpy as np

CONFIG = "config/challenge_corridor.yaml"
FLOOR_PLAN = "config/worlds/corridor.yaml"


def bound(sim, threshold):
    aps = {r["bssid"]: r for r in csv.DictReader(open(os.path.join(sim, "aps.csv")))}
    gt = np.loadtxt(os.path.join(sim, "groundtruth.txt"), comments="#")
    scans = collections.defaultdict(list)
    for r in csv.DictReader(open(os.path.join(sim, "wifi.csv"))):
        scans[float(r["t"])].append((r["bssid"], float(r["rssi_dbm"]), float(r["age_s"])))
    sigma2 = 2.0 ** 2 + 4.0 ** 2  # noise_sigma_db, shadowing_sigma_db of the challenge source
    traces = []
    for t, readings in sorted(scans.items()):
        strong = [x for x in readings if x[1] >= threshold]
        if len(strong) < 3:
            continue
        tm = t - strong[0][2]
        p = np.array([np.interp(tm, gt[:, 0], gt[:, 1]), np.interp(tm, gt[:, 0], gt[:, 2])])
        J = np.zeros((2, 2))
        for b, _, _ in strong:
            r = aps[b]
            d = p - np.array([float(r["x"]), float(r["y"])])
            d2 = d @ d + (float(r["z"]) - 0.5) ** 2
            g = -10 * float(r["eta"]) / math.log(10) * d / d2
            J += np.outer(g, g) / sigma2
        traces.append(np.trace(np.linalg.inv(J)))
    return len(traces), math.sqrt(np.mean(traces)), aps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wisp", default="build/wisp")
    ap.add_argument("--out", default="out/wifi_crb")
    ap.add_argument("--laps", type=int, default=2)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--threshold", type=float, default=-75)
    a = ap.parse_args()
    print("| seed | model | scans | CRB RMSE [m] | tracking RMSE [m] | median [m] | max [m] |"
          " ratio (bar <= 1.5) | track ms (median) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for seed in [int(s) for s in a.seeds.split(",")]:
        out = os.path.join(a.out, f"seed{seed}")
        sim, mapdir = os.path.join(out, "sim"), os.path.join(out, "map")
        os.makedirs(mapdir, exist_ok=True)
        common = ["--set", "sources.0.camera.enabled=false", "--set", f"sources.0.robot.laps={a.laps}",
                  "--set", f"run.seed={seed}"]
        subprocess.run([a.wisp, "simulate", CONFIG, "--output", sim] + common, check=True,
                       stdout=subprocess.DEVNULL)
        scans, crb, aps = bound(sim, a.threshold)
        with open(os.path.join(mapdir, "aps.csv"), "w") as f:
            f.write("ap_id,x_m,y_m,p0_dbm,eta,sigma_db,observations,cov_xx,cov_xy,cov_yy\n")
            for b, r in aps.items():
                f.write(f"{b},{r['x']},{r['y']},{r['p0_dbm']},{r['eta']},4.47,100,0,0,0\n")
        open(os.path.join(mapdir, "radiomap.csv"), "w").write(
            "fingerprint,t_s,x_m,y_m,ap_id,rssi_dbm\n")
        for name, walls in (("log-distance", ""),
                            ("multi-wall", f", floor_plan: {os.path.abspath(FLOOR_PLAN)}")):
            # Track every scan with the true map; nothing is mapped (no survey stream).
            run_dir = os.path.join(out, name)
            sensor = ("sensors=[{type: wifi_rssi, inputs: [wifi, groundtruth], pose_source: groundtruth, "
                      f"survey_stream: none, load_map: {os.path.abspath(mapdir)}, "
                      f"rssi_threshold_dbm: {a.threshold}, "
                      "model: {ap_height_m: 2.0, sigma_db: 4.47" + walls + "}}]")
            subprocess.run([a.wisp, "run", CONFIG, "--quiet", "--output", run_dir, "--set", sensor,
                            "--set", "fusion.mode=all"] + common, check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            row(seed, name, scans, crb, run_dir)
        # WiFi SLAM: the map built online from the poses of odometry + WiFi fixes, each scan
        # tracked before it is mapped; scored after aligning the estimator's frame to the truth.
        run_dir = os.path.join(out, "online")
        sensors = ("sensors=[{type: wifi_rssi, inputs: [wifi, groundtruth], pose_source: estimator, "
                   f"rssi_threshold_dbm: {a.threshold}, min_observations: 5, "
                   "mapping: {position_prior_sigma_m: 10}, tracking: {information_scale: 0.1}, "
                   "model: {ap_height_m: 2.0, sigma_db: 4.47}}, {type: odometry, every_n: 5}]")
        subprocess.run([a.wisp, "run", CONFIG, "--quiet", "--output", run_dir, "--set", sensors,
                        "--set", "fusion.mode=all"] + common, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        row(seed, "online map (odometry + WiFi SLAM)", scans, crb, run_dir)


def row(seed, name, scans, crb, run_dir):
    m = json.load(open(os.path.join(run_dir, "metrics.json")))["sensors"]["wifi_rssi"]
    rmse = m["tracking_rmse_m"]
    print(f"| {seed} | {name} | {scans} | {crb:.3f} | {rmse:.3f} | {m['tracking_median_m']:.3f} |"
          f" {m['tracking_max_m']:.3f} | {rmse / crb:.2f} | {m['timing.track_ms_median']:.2f} |")


if __name__ == "__main__":
    main()
