#!/usr/bin/env python3
"""Offline AP models on the herolab robot logs (Datasets 1-5, AP at (9, 0)), the numbers in
plugins/wifi_rssi/README.md ("herolab"). Needs numpy and scipy (Debian: python3-numpy,
python3-scipy); not part of any test.

    python3 bench/wifi_herolab_models.py

Per dataset: (a) joint isotropic fit (one AP for the five antennas, per-antenna P(d0), shared
eta, antenna offsets); (b) the same with eta fixed at 2; (c) with a directional gain
a*cos(phi)+b*sin(phi) per antenna; (d) direction only (each scan's common mode removed);
(e) correlation of front-minus-back RSSI with cos(bearing to (9, 0)).
"""
import os
import numpy as np
from scipy.optimize import least_squares

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data",
                    "wifi", "herolab-robot")
OFF = np.array([[0.6, 0.5], [0.6, -0.5], [-0.6, 0.5], [-0.6, -0.5], [0, 0]])  # UL UR LL LR C


def load(n):
    with open(os.path.join(DATA, f"Dataset{n}.datalog")) as f:
        next(f)
        return np.array([[float(x) for x in l.split()[:20]] for l in f if len(l.split()) >= 20])


def readings(a):
    yaw = 2 * np.arctan2(a[:, 7], a[:, 8])
    X, Y, R, K, TH = [], [], [], [], []
    for k in range(5):
        v = a[:, 15 + k]
        ok = (v < 0) & (v > -120)  # raw dBm; positive values are garbage
        c, s = np.cos(yaw[ok]), np.sin(yaw[ok])
        X.append(a[ok, 3] + c * OFF[k, 0] - s * OFF[k, 1])
        Y.append(a[ok, 4] + s * OFF[k, 0] + c * OFF[k, 1])
        R.append(v[ok]); K.append(np.full(ok.sum(), k)); TH.append(yaw[ok])
    return map(np.concatenate, (X, Y, R, K, TH))


def joint(X, Y, R, K, TH, directional, eta=None):
    def design(px, py):
        L = -10 * np.log10(np.maximum(np.hypot(X - px, Y - py), 1.0))
        phi = np.arctan2(py - Y, px - X) - TH
        cols = [(K == k).astype(float) for k in range(5)]
        if eta is None:
            cols.append(L)
        if directional:
            for k in range(5):
                cols += [np.cos(phi) * (K == k), np.sin(phi) * (K == k)]
        return np.stack(cols, 1), L

    def res(p):
        A, L = design(*p)
        Rr = R if eta is None else R - eta * L
        return Rr - A @ np.linalg.lstsq(A, Rr, rcond=None)[0]

    best = min((least_squares(res, s, loss="cauchy", f_scale=6.0)
                for s in [(x, y) for x in (0, 5, 10, 15) for y in (-8, 0, 8)]),
               key=lambda r: r.cost)
    return best.x, np.sqrt(np.mean(res(best.x) ** 2))


def direction_only(a):
    raw = a[:, 15:20]
    ok = np.all((raw < 0) & (raw > -120), 1)
    X, Y, R = a[ok, 3], a[ok, 4], raw[ok]
    TH = 2 * np.arctan2(a[ok, 7], a[ok, 8])
    Rc = (R - R.mean(1, keepdims=True)).reshape(-1)

    def res(p):
        phi = np.arctan2(p[1] - Y, p[0] - X) - TH
        n = len(X)
        A = np.zeros((n, 5, 15))
        for j in range(5):
            A[:, j, j] = 1
            A[:, j, 5 + 2 * j] = np.cos(phi)
            A[:, j, 6 + 2 * j] = np.sin(phi)
        A = (A - A.mean(1, keepdims=True)).reshape(n * 5, -1)
        return Rc - A @ np.linalg.lstsq(A, Rc, rcond=None)[0]

    grid = [(x, y) for x in np.arange(-16, 26, 2.0) for y in np.arange(-16, 26, 2.0)]
    start = min(grid, key=lambda p: np.sum(res(p) ** 2))
    return least_squares(res, start).x


def doa_corr(a):
    raw = a[:, 15:20].copy()
    raw[(raw >= 0) | (raw < -120)] = np.nan
    fb = np.nanmean(raw[:, 0:2], 1) - np.nanmean(raw[:, 2:4], 1)
    yaw = 2 * np.arctan2(a[:, 7], a[:, 8])
    phi = np.arctan2(-a[:, 4], 9 - a[:, 3]) - yaw
    ok = ~np.isnan(fb)
    return np.corrcoef(np.cos(phi[ok]), fb[ok])[0, 1]


def main():
    print("| dataset | (a) joint iso err m | (b) eta=2 err m | (c) directional err m | "
          "(d) direction-only err m | (e) corr front-back vs cos bearing |")
    print("|---|---|---|---|---|---|")
    err = lambda p: np.hypot(p[0] - 9, p[1])
    for n in range(1, 6):
        a = load(n)
        X, Y, R, K, TH = readings(a)
        pa, _ = joint(X, Y, R, K, TH, False)
        pb, _ = joint(X, Y, R, K, TH, True, eta=2.0)
        pc, _ = joint(X, Y, R, K, TH, True)
        pd = direction_only(a)
        print(f"| {n} | {err(pa):.2f} | {err(pb):.2f} | {err(pc):.2f} | {err(pd):.2f} | "
              f"{doa_corr(a):.2f} |")


if __name__ == "__main__":
    main()
