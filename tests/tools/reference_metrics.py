#!/usr/bin/env python3
"""Independent reference values for wisp's trajectory evaluation tests.

Recomputes ATE and RPE on the real trajectories in ../shared/data/traj/ with numpy only,
following evo's semantics (evo/core/sync.py, filters.py, geometry.py, metrics.py) but
written from scratch, so that tests/unit/evaluation_test.cpp checks wisp against numbers
it did not produce itself. Run once with

    /usr/bin/python3 tests/tools/reference_metrics.py [DATA_DIR]

and paste the printed rows into kReferenceCases in evaluation_test.cpp.

Deliberately different from the C++ code where it can be: poses are 4x4 matrices,
association is a brute-force argmin, Umeyama is an explicit SVD, and sums are numpy's.

KITTI files print rotations with 7-9 digits, so they are orthonormal only to ~1e-7 (8e-7 in
KITTI_00_ORB.txt). evo keeps them as read and inverts them by transposing; wisp stores a
unit quaternion (Eigen's Quaterniond(R), normalised), which cannot hold a non-orthonormal
matrix. Hence two KITTI rows: "kitti_00" is evo exactly (raw matrices), "kitti_00_unit" is
the same pipeline on the rotation wisp stores, converted here the way Eigen converts it.
The difference between the two is the size of evo's own rounding artefact.
"""
import os
import sys

import numpy as np

# --- reading -------------------------------------------------------------------------------


def quaternion_to_matrix(qx, qy, qz, qw):
    """Rotation matrix of a quaternion, normalised first (as evo's transformations.py)."""
    q = np.array([qw, qx, qy, qz], dtype=np.float64)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def read_tum(path):
    stamps, poses = [], []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            v = [float(x) for x in line.split()]
            assert len(v) == 8, line
            pose = np.eye(4)
            pose[:3, :3] = quaternion_to_matrix(*v[4:8])
            pose[:3, 3] = v[1:4]
            stamps.append(v[0])
            poses.append(pose)
    return np.array(stamps), poses


def eigen_quaternion_rotation(r):
    """The rotation of Eigen's Quaterniond(Matrix3d) (Shoemake's method), normalised."""
    tr = np.trace(r)
    q = np.zeros(4)  # x y z w
    if tr > 0:
        t = np.sqrt(tr + 1.0)
        q[3] = 0.5 * t
        t = 0.5 / t
        q[0:3] = [(r[2, 1] - r[1, 2]) * t, (r[0, 2] - r[2, 0]) * t, (r[1, 0] - r[0, 1]) * t]
    else:
        i = 0
        if r[1, 1] > r[0, 0]:
            i = 1
        if r[2, 2] > r[i, i]:
            i = 2
        j, k = (i + 1) % 3, (i + 2) % 3
        t = np.sqrt(r[i, i] - r[j, j] - r[k, k] + 1.0)
        q[i] = 0.5 * t
        t = 0.5 / t
        q[3] = (r[k, j] - r[j, k]) * t
        q[j] = (r[j, i] + r[i, j]) * t
        q[k] = (r[k, i] + r[i, k]) * t
    return quaternion_to_matrix(*q)


def read_kitti(path, unit_rotations=False):
    poses = []
    with open(path) as f:
        for line in f:
            if not line.strip():
                continue
            v = [float(x) for x in line.split()]
            assert len(v) == 12, line
            pose = np.eye(4)
            pose[:3, :] = np.array(v).reshape(3, 4)  # rotation kept as given (evo)
            if unit_rotations:
                pose[:3, :3] = eigen_quaternion_rotation(pose[:3, :3])
            poses.append(pose)
    return np.arange(len(poses), dtype=np.float64), poses


# --- association (evo sync.associate_trajectories) ----------------------------------------


def associate(ref_stamps, est_stamps, max_diff):
    """(ref index, est index) pairs: the shorter trajectory's stamps each take the first
    nearest stamp of the longer one (the estimate when the lengths are equal)."""
    est_longer = len(est_stamps) > len(ref_stamps)
    short, long_ = (ref_stamps, est_stamps) if est_longer else (est_stamps, ref_stamps)
    pairs = []
    for i, s in enumerate(short):
        diffs = np.abs(long_ - s)
        j = int(np.argmin(diffs))  # first minimum on ties
        if diffs[j] <= max_diff:
            pairs.append((i, j) if est_longer else (j, i))
    return pairs


# --- alignment -----------------------------------------------------------------------------


def umeyama(x, y, with_scale):
    """Least-squares s, R, t with y ~ s R x + t for 3xN point sets (Umeyama 1991)."""
    n = x.shape[1]
    mx, my = x.mean(axis=1), y.mean(axis=1)
    xc, yc = x - mx[:, None], y - my[:, None]
    var_x = np.sum(xc * xc) / n
    cov = yc @ xc.T / n
    u, d, vt = np.linalg.svd(cov)
    s_mat = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s_mat[2, 2] = -1
    r = u @ s_mat @ vt
    c = np.trace(np.diag(d) @ s_mat) / var_x if with_scale else 1.0
    t = my - c * r @ mx
    return r, t, c


def se3_inverse(p):
    inv = np.eye(4)
    inv[:3, :3] = p[:3, :3].T
    inv[:3, 3] = -p[:3, :3].T @ p[:3, 3]
    return inv


def align(ref, est, method):
    """The estimate poses moved onto the reference as evo does: scale the positions, then
    left-multiply an SE(3) matrix."""
    if method == "none":
        return [p.copy() for p in est]
    if method == "origin":
        t = ref[0] @ se3_inverse(est[0])
        return [t @ p for p in est]
    x = np.array([p[:3, 3] for p in est]).T
    y = np.array([p[:3, 3] for p in ref]).T
    r, t, c = umeyama(x, y, method == "sim3")
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, t
    out = []
    for p in est:
        q = p.copy()
        q[:3, 3] *= c
        out.append(m @ q)
    return out


# --- metrics -------------------------------------------------------------------------------


def stats(e):
    e = np.asarray(e, dtype=np.float64)
    return dict(rmse=float(np.sqrt(np.mean(e ** 2))), mean=float(np.mean(e)),
                median=float(np.median(e)), std=float(np.std(e)), min=float(np.min(e)),
                max=float(np.max(e)), count=int(e.size))


def ate(ref, est):
    return [float(np.linalg.norm(p[:3, 3] - q[:3, 3])) for q, p in zip(ref, est)]


def pairs_by_frames(n, delta):
    ids = list(range(0, n, int(delta)))
    return list(zip(ids, ids[1:]))


def pairs_by_accumulation(steps, delta):
    """evo's consecutive path pairs: steps[i] is the increment from pose i-1 to i (steps[0]
    = 0). An index is recorded each time the running sum reaches delta, then the sum
    restarts; pairs join successive recorded indices (index 0 is not recorded)."""
    ids, acc = [], 0.0
    for i, step in enumerate(steps):
        acc += step
        if acc >= delta:
            ids.append(i)
            acc = 0.0
    return list(zip(ids, ids[1:]))


def rpe(ref, est, stamps, delta, unit):
    if unit == "f":
        pairs = pairs_by_frames(len(est), delta)
    elif unit == "m":
        steps = [0.0] + [float(np.linalg.norm(b[:3, 3] - a[:3, 3])) for a, b in zip(est, est[1:])]
        pairs = pairs_by_accumulation(steps, delta)
    else:
        steps = [0.0] + [float(b - a) for a, b in zip(stamps, stamps[1:])]
        pairs = pairs_by_accumulation(steps, delta)
    errors = []
    for i, j in pairs:
        q_rel = se3_inverse(ref[i]) @ ref[j]
        p_rel = se3_inverse(est[i]) @ est[j]
        e = se3_inverse(q_rel) @ p_rel
        errors.append(float(np.linalg.norm(e[:3, 3])))
    return errors


# --- cases ---------------------------------------------------------------------------------

PAIRS = [
    # name, format, reference, estimate
    ("fr1_xyz", "tum", "freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt"),
    ("fr2_desk", "tum", "fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt"),
    ("kitti_00", "kitti", "KITTI_00_gt.txt", "KITTI_00_ORB.txt"),
    ("kitti_00_unit", "kitti_unit", "KITTI_00_gt.txt", "KITTI_00_ORB.txt"),
]
ATE_ALIGNMENTS = ["se3", "sim3", "none", "origin"]
# (alignment, delta, unit) per pair
RPE_CASES = {
    "fr1_xyz": [("none", 1, "f"), ("none", 10, "f"), ("none", 0.5, "m"), ("sim3", 0.1, "m"),
                ("none", 1.0, "s")],
    "fr2_desk": [("none", 1, "f"), ("none", 1.0, "m"), ("none", 0.5, "m"), ("none", 2.0, "s")],
    "kitti_00": [("none", 1, "f"), ("none", 1.0, "m"), ("none", 100.0, "m"), ("sim3", 1.0, "m"),
                 ("none", 10.0, "s")],
}
RPE_CASES["kitti_00_unit"] = RPE_CASES["kitti_00"]
MAX_DIFF = 0.02


def rotation_defect(poses):
    return max(float(np.abs(p[:3, :3].T @ p[:3, :3] - np.eye(3)).max()) for p in poses)


def matched(fmt, ref_path, est_path):
    if fmt == "tum":
        (rt, rp), (et, ep) = read_tum(ref_path), read_tum(est_path)
    else:
        unit = fmt == "kitti_unit"
        (rt, rp), (et, ep) = read_kitti(ref_path, unit), read_kitti(est_path, unit)
        print("    // %s: max |R^T R - I| reference %.3g, estimate %.3g"
              % (os.path.basename(est_path), rotation_defect(rp), rotation_defect(ep)))
    if fmt != "tum":
        assert len(rp) == len(ep)
        return [p for p in rp], [p for p in ep], et
    pairs = associate(rt, et, MAX_DIFF)
    return [rp[i] for i, _ in pairs], [ep[j] for _, j in pairs], np.array([et[j] for _, j in pairs])


def row(name, metric, alignment, delta, unit, s):
    return ('    {"%s", "%s", "%s", %s, "%s", %.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %d},'
            % (name, metric, alignment, repr(float(delta)), unit, s["rmse"], s["mean"],
               s["median"], s["std"], s["min"], s["max"], s["count"]))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "..", "shared", "data")
    traj = os.path.join(data, "traj")
    print("    // pair, metric, alignment, delta, unit, rmse, mean, median, std, min, max, count")
    for name, fmt, ref_file, est_file in PAIRS:
        ref, est, stamps = matched(fmt, os.path.join(traj, ref_file), os.path.join(traj, est_file))
        for a in ATE_ALIGNMENTS:
            print(row(name, "ate", a, 0, "-", stats(ate(ref, align(ref, est, a)))))
        for a, delta, unit in RPE_CASES[name]:
            print(row(name, "rpe", a, delta, unit,
                      stats(rpe(ref, align(ref, est, a), stamps, delta, unit))))


if __name__ == "__main__":
    main()
