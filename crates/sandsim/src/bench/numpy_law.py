#!/usr/bin/env python3
"""NumPy reference of sandsim's quasi-static normal law, for `sandsim bench`.

The same law as the Rust kernel (Brzinski, Mayor & Durian, PRL 2013): on
every facet whose outward normal n leads the motion (n . v > 0) the medium
pushes along -n with pressure K z, z the depth below the free surface; each
facet is clipped exactly at the surface (the depth is linear on a triangle,
so the submerged part's integrals have closed forms). Translating bodies
(no rotation), as `sandsim bench` times it. Vectorised over the facets the
way one writes NumPy: no Python loop over facets.

Usage: numpy_law.py CASE.json  (written by `sandsim bench`); prints JSON with
the force (N) and torque about the body origin (N m), world frame, and the
median seconds per evaluation.
"""
import json
import sys
import time

import numpy as np


def wrench(tri, normal, area, rotation, translation, velocity, surface, k):
    """Force and torque (world frame) on triangles `tri` (N, 3, 3), body frame."""
    up = rotation.T @ np.array([0.0, 0.0, 1.0])  # world +z in the body frame
    h0 = surface - translation[2]  # depth of the body origin
    v = rotation.T @ velocity  # body frame
    d = h0 - tri @ up  # (N, 3) vertex depths
    leading = normal @ v > 0.0
    pos = d > 0.0
    count = pos.sum(axis=1)
    # Sort each facet's vertices by depth, deepest first: d0 >= d1 >= d2.
    order = np.argsort(-d, axis=1)
    ds = np.take_along_axis(d, order, axis=1)
    ps = np.take_along_axis(tri, order[:, :, None], axis=1)
    d0, d1, d2 = ds[:, 0], ds[:, 1], ds[:, 2]
    p0, p1, p2 = ps[:, 0], ps[:, 1], ps[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        # One vertex under: the corner triangle at p0 down to the waterline.
        t1 = np.where(count == 1, d0 / (d0 - d1), 0.0)
        t2 = np.where(count == 1, d0 / (d0 - d2), 0.0)
        # Two under: the whole facet minus the emerged corner at p2.
        s0 = np.where(count == 2, d2 / (d2 - d0), 0.0)
        s1 = np.where(count == 2, d2 / (d2 - d1), 0.0)
    # Integrals over a triangle with vertex depths (a, 0, 0): area a / 3 and,
    # for the first moment, (area / 12) (a q_a + a (q_a + q_b + q_c)).
    corner_under = area * t1 * t2
    q1 = p0 + (p1 - p0) * t1[:, None]
    q2 = p0 + (p2 - p0) * t2[:, None]
    under_int = corner_under * d0 / 3.0
    under_mom = (corner_under * d0 / 12.0)[:, None] * (2.0 * p0 + q1 + q2)
    full_int = area * (d0 + d1 + d2) / 3.0
    full_mom = (area / 12.0)[:, None] * (
        d0[:, None] * p0 + d1[:, None] * p1 + d2[:, None] * p2
        + (d0 + d1 + d2)[:, None] * (p0 + p1 + p2)
    )
    corner_over = area * s0 * s1
    r0 = p2 + (p0 - p2) * s0[:, None]
    r1 = p2 + (p1 - p2) * s1[:, None]
    over_int = corner_over * d2 / 3.0
    over_mom = (corner_over * d2 / 12.0)[:, None] * (2.0 * p2 + r0 + r1)
    integral = np.select(
        [count == 3, count == 2, count == 1], [full_int, full_int - over_int, under_int], 0.0
    )
    moment = np.select(
        [count[:, None] == 3, count[:, None] == 2, count[:, None] == 1],
        [full_mom, full_mom - over_mom, under_mom],
        0.0,
    )
    integral = np.where(leading, integral, 0.0)
    moment = np.where(leading[:, None], moment, 0.0)
    force = -k * (integral @ normal)
    torque = -k * np.cross(moment, normal).sum(axis=0)
    return rotation @ force, rotation @ torque


def main():
    with open(sys.argv[1]) as f:
        case = json.load(f)
    tri = np.fromfile(case["triangles"], dtype="<f8").reshape(-1, 3, 3)
    e1 = tri[:, 1] - tri[:, 0]
    e2 = tri[:, 2] - tri[:, 0]
    cross = np.cross(e1, e2)
    twice_area = np.linalg.norm(cross, axis=1)
    normal = cross / twice_area[:, None]
    area = twice_area / 2.0
    args = (
        tri,
        normal,
        area,
        np.array(case["rotation"]).reshape(3, 3),
        np.array(case["translation"]),
        np.array(case["velocity"]),
        case["surface"],
        case["k"],
    )
    force, torque = wrench(*args)
    times = []
    deadline = time.perf_counter() + case.get("seconds", 1.0)
    while len(times) < 5 or time.perf_counter() < deadline:
        t = time.perf_counter()
        wrench(*args)
        times.append(time.perf_counter() - t)
    json.dump(
        {
            "force": force.tolist(),
            "torque": torque.tolist(),
            "seconds_per_evaluation": float(np.median(times)),
            "evaluations": len(times),
            "facets": len(tri),
            "numpy": np.__version__,
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
