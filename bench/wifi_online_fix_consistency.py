#!/usr/bin/env python3
"""Are the WiFi fixes of a run on an online AP map worth what their covariance claims once
many are combined? For one `wisp run` with wifi_rssi's `estimates_file` set (the fixes and the
truth nearest in time, in the truth's frame, and each fix's covariance as handed to the
estimator), it combines the fixes of each block of consecutive ones (generalised least
squares, as the estimator would if they were independent) and scores the block's mean error
under the combined covariance: d² is χ²(2) when the covariances are right (mean 2). The same
is done with the run's online estimate in place of the truth (`trajectory_online.tum`, what the
estimator believed at each step, moved into the truth's frame by the rigid fit of
`trajectory.tum` onto `trajectory_aligned.tum`): the innovations that
`tracking.self_calibrate` sees. Windows (t0:t1, seconds) are scored the same way, e.g. a
scenario's blind stretches.

  /usr/bin/python3 bench/wifi_online_fix_consistency.py RUN_DIR FIXES_CSV [--block 17] [t0:t1 ...]

Needs numpy."""
import argparse
import csv
import math
import os

import numpy as np


def load_fixes(path):
    """(t, fix, covariance, truth) of each scan with a fix."""
    out = []
    for r in csv.DictReader(open(path)):
        if not (r["fix_x_m"] and r["fix_cov_xx_m2"] and r["truth_x_m"]):
            continue
        c = np.array([[float(r["fix_cov_xx_m2"]), float(r["fix_cov_xy_m2"])],
                      [float(r["fix_cov_xy_m2"]), float(r["fix_cov_yy_m2"])]])
        out.append((float(r["t_s"]), np.array([float(r["fix_x_m"]), float(r["fix_y_m"])]), c,
                    np.array([float(r["truth_x_m"]), float(r["truth_y_m"])])))
    return out


def tum(path):
    a = np.loadtxt(path, comments="#", ndmin=2)
    return a[:, 0], a[:, 1:3]


def online_reference(run):
    """t -> the online estimate at t in the truth's frame."""
    t, est = tum(os.path.join(run, "trajectory.tum"))
    ta, aligned = tum(os.path.join(run, "trajectory_aligned.tum"))
    p = est[np.searchsorted(t, ta).clip(0, len(t) - 1)]
    mp, mq = p.mean(0), aligned.mean(0)
    u, _, vt = np.linalg.svd((p - mp).T @ (aligned - mq))
    d = np.diag([1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    rot = vt.T @ d @ u.T
    to, on = tum(os.path.join(run, "trajectory_online.tum"))
    on = on @ rot.T + (mq - rot @ mp)
    return lambda s: np.array([np.interp(s, to, on[:, 0]), np.interp(s, to, on[:, 1])])


def combine(errors, covariances):
    """GLS mean error, its claimed covariance and d² under it."""
    info = sum(np.linalg.inv(c) for c in covariances)
    mean = np.linalg.solve(info, sum(np.linalg.inv(c) @ e for e, c in zip(errors, covariances)))
    return mean, np.linalg.inv(info), float(mean @ info @ mean)


def report(name, rows, block, windows):
    e = [r[1] for r in rows]
    c = [r[2] for r in rows]
    single = [float(x @ np.linalg.solve(s, x)) for x, s in zip(e, c)]
    m, s, d2 = combine(e, c)
    print(f"{name}: {len(rows)} fixes, RMSE {math.sqrt(np.mean([x @ x for x in e])):.2f} m, "
          f"median single d² {np.median(single):.3f} (1.39 if right); all combined: "
          f"({m[0]:+.2f}, {m[1]:+.2f}) m for σ ({math.sqrt(s[0, 0]):.2f}, {math.sqrt(s[1, 1]):.2f}), d² {d2:.1f}")
    d2s = [combine(e[k:k + block], c[k:k + block])[2] for k in range(0, len(e) - block + 1, block)]
    print(f"  blocks of {block}: {len(d2s)}, mean d² {np.mean(d2s):.1f}, median {np.median(d2s):.1f} (2, 1.39 if right)")
    for t0, t1 in windows:
        sel = [i for i, r in enumerate(rows) if t0 <= r[0] <= t1]
        if len(sel) < 2:
            continue
        m, s, d2 = combine([e[i] for i in sel], [c[i] for i in sel])
        print(f"  {t0:.0f}-{t1:.0f} s: {len(sel)} fixes, ({m[0]:+.2f}, {m[1]:+.2f}) m for σ "
              f"({math.sqrt(s[0, 0]):.2f}, {math.sqrt(s[1, 1]):.2f}), d² {d2:.1f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("fixes")
    ap.add_argument("--block", type=int, default=17)
    ap.add_argument("windows", nargs="*", help="t0:t1 in seconds")
    a = ap.parse_args()
    windows = [tuple(map(float, w.split(":"))) for w in a.windows]
    fixes = load_fixes(a.fixes)
    report("against the truth", [(t, f - g, c) for t, f, c, g in fixes], a.block, windows)
    ref = online_reference(a.run)
    report("against the online estimate", [(t, f - ref(t), c) for t, f, c, _ in fixes], a.block, windows)


if __name__ == "__main__":
    main()
