#!/usr/bin/env python3
"""An independent numpy reference for `wisp eval`: evo's documented algorithms written again.

  association   evo.core.sync.associate_trajectories: the shorter trajectory is iterated,
                each stamp takes the nearest stamp of the other (first on a tie), kept within
                t_max_diff; no de-duplication
  alignment     evo.core.geometry.umeyama_alignment (Umeyama 1991, eq. 34-43) applied as
                PosePath3D.align: positions scaled, then the rigid part left-multiplied
  alignment -s  the scale of that fit alone, applied to the positions (evo's -s without -a)
  APE           E = P^-1 Q (P estimate, Q reference); trans_part is |p - q|
  RPE           E = (Qi^-1 Qj)^-1 (Pi^-1 Pj) over evo's pairs (filters.filter_pairs_by_index,
                filter_pairs_by_path, filter_pairs_by_angle), consecutive or all pairs,
                chosen on the estimate
  relations     trans_part |t(E)|, rot_part |R(E) - I|_F, full |E - I|_F, angle of R(E)
  KITTI         the devkit's segment errors (evaluate_odometry.cpp): segments of 100..800 m
                of the reference from every 10th pose, distances summed in float32 as there

Usage:
  evo_reference.py --data DIR                 print the reference figures as JSON
  evo_reference.py --data DIR --wisp BINARY   run `wisp eval --json` on the same cases and
                                              compare; exit 1 if any figure is off by more
                                              than 1e-6 relative, 77 when numpy or the data
                                              is missing (ctest's skip code)

KITTI files print rotations orthonormal to ~1e-7 only, and wisp stores rotations as unit
quaternions; the comparison therefore converts each KITTI matrix to a quaternion the standard
way (largest-diagonal branch, then normalised) before anything else. --kitti-as-printed keeps
the matrices as evo does, to show how far that moves the figures.
"""
import argparse
import json
import os
import subprocess
import sys

SKIP = 77
try:
    import numpy as np
except ImportError:  # the ctest runs without numpy on some machines
    print("SKIPPED: numpy is not installed for " + sys.executable)
    sys.exit(SKIP)

REL_TOL = 1e-6
ABS_FLOOR = 1e-12  # values zero up to rounding are compared absolutely

DATASETS = {
    "fr1_xyz": ("freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt", "tum"),
    "fr2_desk": ("fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", "tum"),
    "kitti_00": ("KITTI_00_gt.txt", "KITTI_00_ORB.txt", "kitti"),
}
ALIGNMENTS = {"none": [], "-a": ["-a"], "-as": ["-as"], "-s": ["-s"]}
RELATIONS = ["trans_part", "angle_deg", "full"]
RPE_CASES = [  # delta, unit, all_pairs
    (1, "f", False), (1, "f", True), (1, "m", False), (1, "m", True), (5, "d", False)]


# --- poses -------------------------------------------------------------------------------------

def quat_to_matrix(x, y, z, w):
    q = np.array([w, x, y, z], dtype=float)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_unit_rotation(m):
    """The rotation of the unit quaternion of m (largest-diagonal branch for stability)."""
    tr = np.trace(m)
    if tr > 0:
        t = np.sqrt(tr + 1.0)
        w = 0.5 * t
        t = 0.5 / t
        x, y, z = (m[2, 1] - m[1, 2]) * t, (m[0, 2] - m[2, 0]) * t, (m[1, 0] - m[0, 1]) * t
        return quat_to_matrix(x, y, z, w)
    i = int(np.argmax(np.diag(m)))
    j, k = (i + 1) % 3, (i + 2) % 3
    t = np.sqrt(m[i, i] - m[j, j] - m[k, k] + 1.0)
    v = np.zeros(3)
    v[i] = 0.5 * t
    t = 0.5 / t
    w = (m[k, j] - m[j, k]) * t
    v[j] = (m[j, i] + m[i, j]) * t
    v[k] = (m[k, i] + m[i, k]) * t
    return quat_to_matrix(v[0], v[1], v[2], w)


def read_tum(path):
    rows = np.loadtxt(path, comments="#", ndmin=2)
    poses = np.tile(np.eye(4), (len(rows), 1, 1))
    for n, r in enumerate(rows):
        poses[n, :3, :3] = quat_to_matrix(r[4], r[5], r[6], r[7])
        poses[n, :3, 3] = r[1:4]
    return rows[:, 0], poses


def read_kitti(path, as_printed):
    rows = np.loadtxt(path, comments="#", ndmin=2)
    poses = np.tile(np.eye(4), (len(rows), 1, 1))
    poses[:, :3, :] = rows.reshape(-1, 3, 4)
    if not as_printed:
        for p in poses:
            p[:3, :3] = matrix_to_unit_rotation(p[:3, :3])
    return np.arange(len(rows), dtype=float), poses


def se3_inverse(p):
    out = np.eye(4)
    out[:3, :3] = p[:3, :3].T
    out[:3, 3] = -p[:3, :3].T @ p[:3, 3]
    return out


# --- association and alignment -----------------------------------------------------------------

def associate(ref_t, est_t, max_diff):
    est_longer = len(est_t) > len(ref_t)
    short, long_ = (ref_t, est_t) if est_longer else (est_t, ref_t)
    pairs = []
    for i, stamp in enumerate(short):
        diffs = np.abs(long_ - stamp)
        j = int(np.argmin(diffs))
        if diffs[j] <= max_diff:
            pairs.append((i, j) if est_longer else (j, i))
    return [p[0] for p in pairs], [p[1] for p in pairs]


def umeyama(x, y, with_scale):
    """Least-squares r, t, c with y ~ c r x + t; x, y are 3 x n."""
    n = x.shape[1]
    mx, my = x.mean(axis=1), y.mean(axis=1)
    xc, yc = x - mx[:, None], y - my[:, None]
    sigma_x = np.sum(xc * xc) / n
    cov = yc @ xc.T / n
    u, d, vt = np.linalg.svd(cov)
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[2, 2] = -1
    r = u @ s @ vt
    c = np.trace(np.diag(d) @ s) / sigma_x if with_scale else 1.0
    return r, my - c * r @ mx, c


def align(ref, est, how):
    if how == "none":
        return est
    r, t, c = umeyama(est[:, :3, 3].T, ref[:, :3, 3].T, how in ("-as", "-s"))
    out = est.copy()
    out[:, :3, 3] *= c
    if how == "-s":  # evo's -s alone: the scale only
        return out
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = r, t
    return np.einsum("ij,njk->nik", T, out)


# --- errors ------------------------------------------------------------------------------------

def rotation_angle(r):
    """Angle of a rotation matrix from its sine and cosine (exact near zero as well)."""
    sin = 0.5 * np.linalg.norm([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    cos = 0.5 * (np.trace(r) - 1.0)
    return np.arctan2(sin, cos)


def relation_error(E, relation):
    if relation == "trans_part":
        return np.linalg.norm(E[:3, 3])
    if relation == "rot_part":
        return np.linalg.norm(E[:3, :3] - np.eye(3))
    if relation == "full":
        return np.linalg.norm(E - np.eye(4))
    if relation == "angle_rad":
        return rotation_angle(E[:3, :3])
    if relation == "angle_deg":
        return np.rad2deg(rotation_angle(E[:3, :3]))
    raise ValueError(relation)


def ape(ref, est, relation):
    if relation == "trans_part":
        return np.linalg.norm(est[:, :3, 3] - ref[:, :3, 3], axis=1)
    return np.array([relation_error(se3_inverse(p) @ q, relation) for p, q in zip(est, ref)])


def pairs_by_index(n, delta, all_pairs):
    if all_pairs:
        return [(i, i + delta) for i in range(n) if i + delta < n]
    ids = list(range(0, n, delta))
    return list(zip(ids, ids[1:]))


def pairs_by_path(positions, delta, tol, all_pairs):
    steps = np.linalg.norm(positions[1:] - positions[:-1], axis=1)
    if all_pairs:
        distances = np.concatenate(([0.0], np.cumsum(steps)))
        pairs = []
        for i in range(len(distances) - 1):
            ahead = distances[i + 1:] - distances[i]
            k = int(np.argmin(np.abs(ahead - delta)))
            if abs(ahead[k] - delta) <= tol:
                pairs.append((i, k + i + 1))
        return pairs
    ids, path = [], 0.0
    for i in range(len(positions)):
        path += steps[i - 1] if i > 0 else 0.0
        if path >= delta:
            ids.append(i)
            path = 0.0
    return list(zip(ids, ids[1:]))


def pairs_by_angle(poses, delta):
    """Consecutive pairs where the summed angle between successive poses reaches delta."""
    steps = [rotation_angle(p[:3, :3].T @ q[:3, :3]) for p, q in zip(poses, poses[1:])]
    pairs, total, start = [], 0.0, 0
    for i, step in enumerate(steps):
        total += step
        if total >= delta:
            pairs.append((start, i + 1))
            total, start = 0.0, i + 1
    return pairs


def rpe(ref, est, relation, delta, unit, all_pairs, delta_tol=0.1):
    if unit == "d":
        pairs = pairs_by_angle(est, np.deg2rad(delta))
    elif unit == "f":
        pairs = pairs_by_index(len(est), int(delta), all_pairs)
    else:
        pairs = pairs_by_path(est[:, :3, 3], delta, delta * delta_tol, all_pairs)
    errors = []
    for i, j in pairs:
        q_rel = se3_inverse(ref[i]) @ ref[j]
        p_rel = se3_inverse(est[i]) @ est[j]
        errors.append(relation_error(se3_inverse(q_rel) @ p_rel, relation))
    return np.array(errors)


def stats(errors):
    return {"rmse": float(np.sqrt(np.mean(errors ** 2))), "mean": float(np.mean(errors)),
            "median": float(np.median(errors)), "std": float(np.std(errors)),
            "min": float(np.min(errors)), "max": float(np.max(errors)), "count": int(len(errors))}


def kitti_segments(ref, est):
    steps = (ref[:-1, :3, 3] - ref[1:, :3, 3]).astype(np.float32)
    dist = np.zeros(len(ref), dtype=np.float32)
    for i, s in enumerate(steps):
        dist[i + 1] = dist[i] + np.sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    t_err, r_err = [], []
    for first in range(0, len(ref), 10):
        for length in range(100, 900, 100):
            beyond = np.nonzero(dist[first:] > dist[first] + np.float32(length))[0]
            if beyond.size == 0:
                continue
            last = first + int(beyond[0])
            gt = se3_inverse(ref[first]) @ ref[last]
            res = se3_inverse(est[first]) @ est[last]
            e = se3_inverse(res) @ gt
            t_err.append(np.linalg.norm(e[:3, 3]) / length)
            r_err.append(np.arccos(np.clip(0.5 * (np.trace(e[:3, :3]) - 1), -1, 1)) / length)
    return {"translation_percent": 100 * float(np.mean(t_err)),
            "rotation_deg_per_100m": 100 * float(np.rad2deg(np.mean(r_err))), "count": len(t_err)}


# --- cases -------------------------------------------------------------------------------------

def load(data, name, kitti_as_printed):
    ref_file, est_file, fmt = DATASETS[name]
    paths = [os.path.join(data, ref_file), os.path.join(data, est_file)]
    if fmt == "kitti":
        (_, ref), (_, est) = (read_kitti(p, kitti_as_printed) for p in paths)
    else:
        (ref_t, ref), (est_t, est) = (read_tum(p) for p in paths)
        ri, ei = associate(ref_t, est_t, 0.01)
        ref, est = ref[ri], est[ei]
    return paths, fmt, ref, est


def cases(data, name, kitti_as_printed):
    """(wisp arguments, metric, reference statistics) for every case of one dataset."""
    paths, fmt, ref, est = load(data, name, kitti_as_printed)
    base = ["--ref", paths[0], "--est", paths[1], "--format", fmt, "--json"]
    out = []
    for how, flags in ALIGNMENTS.items():
        aligned = align(ref, est, how)
        for relation in RELATIONS:
            out.append((base + flags + ["-r", relation], "ate",
                        f"APE {how} {relation}", stats(ape(ref, aligned, relation))))
    for relation in RELATIONS:
        for delta, unit, all_pairs in RPE_CASES:
            args = base + ["-r", relation, "--delta", str(delta), "--delta_unit", unit]
            label = f"RPE {delta} {unit}{' all' if all_pairs else ''} {relation}"
            out.append((args + (["--all_pairs"] if all_pairs else []), "rpe", label,
                        stats(rpe(ref, est, relation, delta, unit, all_pairs))))
    # Scale changes the RPE (rigid alignment does not): -as with a metre delta.
    out.append((base + ["-as", "--delta", "1", "--delta_unit", "m"], "rpe", "RPE 1 m -as",
                stats(rpe(ref, align(ref, est, "-as"), "trans_part", 1, "m", False))))
    if fmt == "kitti":
        out.append((base + ["--kitti_segments"], "kitti_segments", "KITTI segments",
                    kitti_segments(ref, est)))
    return out


def deviation(actual, expected):
    return abs(actual - expected) / max(abs(expected), ABS_FLOOR / REL_TOL)


def compare(wisp, data, kitti_as_printed):
    worst, failures = {}, []
    for name in DATASETS:
        for args, metric, label, expected in cases(data, name, kitti_as_printed):
            run = subprocess.run([wisp, "eval"] + args, capture_output=True, text=True)
            if run.returncode != 0:
                failures.append(f"{name} {label}: wisp exited {run.returncode}: {run.stderr}")
                continue
            got = json.loads(run.stdout)[metric]
            count = got["segments" if metric == "kitti_segments" else "count"]
            if count != expected["count"]:
                failures.append(f"{name} {label}: count {count} != {expected['count']}")
            for key in (k for k in expected if k != "count"):
                d = deviation(got[key], expected[key])
                worst[name] = max(worst.get(name, 0.0), d)
                if d > REL_TOL:
                    failures.append(f"{name} {label} {key}: wisp {got[key]!r} numpy "
                                    f"{expected[key]!r} (relative {d:.3g})")
    for name, d in worst.items():
        print(f"{name}: largest relative deviation of wisp from numpy {d:.3g}")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--data", required=True, help="folder with the trajectory files")
    parser.add_argument("--wisp", help="the wisp binary to compare")
    parser.add_argument("--kitti-as-printed", action="store_true",
                        help="keep KITTI rotation matrices as printed, as evo does")
    a = parser.parse_args()
    missing = [f for ref, est, _ in DATASETS.values() for f in (ref, est)
               if not os.path.exists(os.path.join(a.data, f))]
    if missing:
        print(f"SKIPPED: {', '.join(missing)} not found in {a.data} (see ../shared/data/README.md)")
        return SKIP
    if a.wisp:
        return compare(a.wisp, a.data, a.kitti_as_printed)
    table = {name: {label: s for _, _, label, s in cases(a.data, name, a.kitti_as_printed)}
             for name in DATASETS}
    print(json.dumps(table, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
