#!/usr/bin/env python3
"""The paper's challenge table (Figs. 16-22) on the simulator: for each scenario, the ATE RMSE
and max error of vision only (ORB alone; ORB with its depth fallback), paper-mode fusion,
tightly coupled fusion and the EKF backend (mean over the compare file's seeds), vision's lost
frames, and the loop closures verified, accepted and rejected by WiFi gating, with their
precision against ground truth. "wifi only" is the error of the paper run's own WiFi fixes
(single scans against the AP map built online, scored after aligning the estimator's frame
to the truth as the ATE does).

  /usr/bin/python3 bench/challenges.py [--wisp build/wisp] [--out out/challenges] [--seeds 1,2,3]
                                        [--scenarios corridor,dark,...] [--odometry|--weights|--survey [--laps 3]] [--reuse]
                                        [--executor local|slurm|print] [--compare-arg ARG]...

--weights prints the table of the fixes' weight instead: vision with its depth fallback (no
WiFi), paper-mode fusion with the fixes weighed by their own self-calibrated covariance
(fusion.fix_information_scale 1, tracking.information_scale 1, tracking.self_calibrate) and
paper-mode fusion with the hand-set weights (0.003 on 0.1).

--survey prints the table of fixes made on a site survey's map instead of the online one: three
laps each (--laps), the first driven as a survey (groundtruth.survey_laps 1: wifi_rssi maps that lap's
scans at the true poses and tracks the later laps; no estimator prior holds the frame, as the
survey's does), fixes weighed by their own covariance calibrated on the survey
(tracking.calibrate, scale 1), against vision with its depth fallback over the same three laps;
each with vision's lost frames stated from its tracked frames (covariance.lost_from_tracking,
icp.calibrate) as well, and the survey's map as a GP.

--odometry prints the second table instead: the same scenarios with wheel odometry added
(the sensor config/challenges/common.yaml declares, off in the main table) to vision (ORB with
its depth fallback, no WiFi), to paper-mode fusion and to tightly coupled fusion.

Each scenario is `wisp compare config/compare_challenge_<name>.yaml` (runs in parallel on the
cores); --reuse only re-reads existing outputs. With --executor slurm each scenario is submitted
as a Slurm job array (--compare-arg passes e.g. --partition=P or --time=2:00:00 to `wisp
compare`) and the script stops; once the jobs are done, the same command with --reuse prints the
table (--out must be on a filesystem the nodes share). Two laps of 640x480 frames per run: expect
several minutes per scenario and seed on a 2-core machine. Standard library only."""
import argparse
import json
import os
import subprocess
import sys

SCENARIOS = ["corridor", "dark", "occlusion", "featureless", "lookalike"]

# Vision with its depth fallback alone: no WiFi sensor, every measurement fused, no WiFi loop gate.
VISION_DEPTH_KEYS = "sensors.1.enabled=false, fusion.mode=all, \"sensors.0.loop.wifi_stream=''\""
# The second table's variants, the same for every scenario (they replace the compare file's).
ODOMETRY_VARIANTS = (
    "variants=["
    f"{{name: vision_odometry, set: [{VISION_DEPTH_KEYS}, sensors.2.enabled=true]}}, "
    "{name: paper_odometry, set: [sensors.2.enabled=true]}, "
    "{name: tight_odometry, set: [fusion.mode=tight, sensors.1.emit_rssi=true, "
    "estimator.path_loss.estimate=true, sensors.2.enabled=true]}]")
# The --weights table: the fixes weighed by their own covariance against the hand-set weights.
WEIGHT_VARIANTS = (
    "variants=["
    f"{{name: vision_depth, set: [{VISION_DEPTH_KEYS}]}}, "
    "{name: paper_self_calibrated, set: [fusion.fix_information_scale=1, sensors.1.tracking.information_scale=1, "
    "sensors.1.tracking.self_calibrate=true]}, "
    "{name: paper_hand_set, set: [fusion.fix_information_scale=0.003, sensors.1.tracking.information_scale=0.1, "
    "sensors.1.tracking.self_calibrate=false]}]")
# The --survey table: fixes on a site survey's map (the first of three laps) at scale 1.
SURVEY_KEYS = ("sources.0.groundtruth.survey_laps=1, sensors.1.pose_source=groundtruth, "
               "sensors.1.survey_stream=survey_pose, \"sensors.1.inputs=[wifi, groundtruth, survey_pose]\", "
               "estimator.prior.sigma_xy_m=1000, estimator.prior.sigma_theta_rad=1000, "
               "fusion.fix_information_scale=1, sensors.1.tracking.information_scale=1, "
               "sensors.1.tracking.calibrate=true")
LOST_FROM_TRACKING_KEYS = "sensors.0.covariance.lost_from_tracking=true, sensors.0.icp.calibrate=true"
SURVEY_VARIANTS = (
    "variants=["
    f"{{name: vision_depth, set: [{VISION_DEPTH_KEYS}]}}, "
    f"{{name: vision_depth_lost_from_tracking, set: [{VISION_DEPTH_KEYS}, {LOST_FROM_TRACKING_KEYS}]}}, "
    f"{{name: paper_survey, set: [{SURVEY_KEYS}]}}, "
    f"{{name: paper_survey_lost_from_tracking, set: [{SURVEY_KEYS}, {LOST_FROM_TRACKING_KEYS}]}}, "
    f"{{name: paper_survey_gp, set: [{SURVEY_KEYS}, sensors.1.model.kind=gp]}}]")
# Not the EKF: it takes every RelativePose as its motion step, so vision's and the wheels'
# would both move it (the graph places each between its own two poses).


def loop_stats(run_dir):
    """vision_orb's loop counts; with loop.truth_stream set it scores each loop against ground
    truth (true: keyframes within loop.true_radius_m)."""
    m = json.load(open(os.path.join(run_dir, "metrics.json")))
    v = m.get("sensors", {}).get("vision_orb", {})
    keys = ("verified", "accepted", "rejected_wifi", "rejected_fingerprint", "accepted_true",
            "accepted_false", "rejected_true", "rejected_false")
    out = {k: v.get("loop." + k, 0) for k in keys}
    out["lost"] = v.get("state.lost", 0)
    out["rejected_wifi"] += out.pop("rejected_fingerprint")  # by the fixes or by the radio
    return out


def wifi_only(run_dir):
    """The WiFi fixes' own error against ground truth in that run (wifi_rssi scores them
    when it reads the truth stream): WiFi tracking alone, on the AP map built online."""
    w = json.load(open(os.path.join(run_dir, "metrics.json"))).get("sensors", {}).get("wifi_rssi", {})
    if "tracking_rmse_m" not in w:
        return None
    return w["tracking_rmse_m"], w["tracking_max_m"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wisp", default="build/wisp")
    ap.add_argument("--out", default="out/challenges")
    ap.add_argument("--seeds", default="")
    ap.add_argument("--scenarios", default=",".join(SCENARIOS))
    ap.add_argument("--set", action="append", default=[], help="extra key=value for every run")
    ap.add_argument("--odometry", action="store_true", help="the second table: with wheel odometry")
    ap.add_argument("--weights", action="store_true",
                    help="the fixes' own covariance against the hand-set weights")
    ap.add_argument("--survey", action="store_true",
                    help="fixes on a site survey's map (the first lap a survey)")
    ap.add_argument("--laps", type=int, default=3, help="with --survey: laps in all, the survey's included")
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--executor", default="local", choices=["local", "slurm", "print"])
    ap.add_argument("--compare-arg", action="append", default=[],
                    help="one more argument for `wisp compare` (e.g. --partition=P)")
    a = ap.parse_args()
    if a.odometry and a.out == "out/challenges":
        a.out = "out/challenges_odometry"
    if a.weights and a.out == "out/challenges":
        a.out = "out/challenges_weights"
    if a.survey:
        a.set = [f"sources.0.robot.laps={a.laps}"] + a.set
        if a.out == "out/challenges":
            a.out = "out/challenges_survey"
    rows = []
    for name in a.scenarios.split(","):
        out = os.path.join(a.out, name)
        if not a.reuse:
            cmd = [a.wisp, "compare", f"config/compare_challenge_{name}.yaml", "--output", out, "--quiet"]
            if a.seeds:
                cmd += ["--set", f"seeds=[{a.seeds}]"]
            if a.set:
                cmd += ["--set", "set=[" + ", ".join(a.set) + "]"]
            if a.odometry:
                cmd += ["--set", ODOMETRY_VARIANTS]
            if a.weights:
                cmd += ["--set", WEIGHT_VARIANTS]
            if a.survey:
                cmd += ["--set", SURVEY_VARIANTS]
            cmd += ["--executor", a.executor] + a.compare_arg
            print("$", " ".join(cmd), file=sys.stderr, flush=True)
            subprocess.run(cmd, check=True)
            if a.executor != "local":
                continue
        doc = json.load(open(os.path.join(out, "compare.json")))
        for v in doc["variants"]:
            loops = [loop_stats(os.path.join(out, v["name"], f"seed_{r['seed']}")) for r in v["runs"]]
            tot = {k: sum(l.get(k, 0) for l in loops) for k in loops[0]} if loops else {}
            rows.append((name, v["name"], v["mean"]["ate_rmse_m"], v["mean"]["ate_max_m"],
                         len(v["runs"]), tot))
            survey = v["name"].startswith("paper_survey")
            if v["name"] in ("paper", "paper_odometry", "paper_self_calibrated") or survey:
                fixes = [wifi_only(os.path.join(out, v["name"], f"seed_{r['seed']}")) for r in v["runs"]]
                fixes = [f for f in fixes if f]
                if fixes:
                    rows.append((name, f"wifi only ({v['name'] if survey else 'paper'} run's fixes)",
                                 sum(f[0] for f in fixes) / len(fixes),
                                 sum(f[1] for f in fixes) / len(fixes), len(fixes), {}))
    if not a.reuse and a.executor != "local":
        done = "submitted" if a.executor == "slurm" else "scripts written (not submitted)"
        print(f"{done}; when the jobs are done, rerun with --reuse --out {a.out} for the table",
              file=sys.stderr)
        return
    print("| scenario | variant | ATE RMSE [m] | max [m] | seeds | lost frames | loops verified |"
          " accepted (true/false) | rejected by WiFi fixes or fingerprints (true/false) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, var, rmse, mx, n, t in rows:
        tf = f"{t.get('accepted_true', 0):.0f}/{t.get('accepted_false', 0):.0f}"
        rmse, mx = ("-" if x is None else f"{x:.3f}" for x in (rmse, mx))  # no ATE: a run too short
        print(f"| {name} | {var} | {rmse} | {mx} | {n} | {t.get('lost', 0):.0f} |"
              f" {t.get('verified', 0):.0f} | {t.get('accepted', 0):.0f} ({tf}) |"
              f" {t.get('rejected_wifi', 0):.0f} ({t.get('rejected_true', 0):.0f}/{t.get('rejected_false', 0):.0f}) |")


if __name__ == "__main__":
    main()
