#!/usr/bin/env python3
"""The hexapod of worlds/hexapod.toml in MuJoCo, the peer of `cargo bench -p
sandsim-scene --bench hexapod`: the same robot (robots/hexapod/hexapod.urdf
read here: masses, inertias, hips, the C-leg mesh), the same servos (20 N m/rad,
0.5 N m s/rad about the gait's reference angle and rate, 15 N m at most), the
same tripod gait (RHex's Buehler clock, 60 degrees of stance, duty 0.5, period
1 s), dt = 1 ms, stepped from Python, three worlds:

- floating: 5 m up under 1e-3 m/s^2, the legs turning (no contact);
- rigid: walking on a rigid plane at the sand's surface (MuJoCo's contacts);
- sand: no contact; on every leg the paper's law computed in NumPy each step
  and applied through `xfrc_applied`: on each facet whose outward normal
  leads its motion and whose centroid is below the surface, `alpha mu rho g z A`
  along the inward normal (facet centroids, no clipping: the cheapest form one
  writes in NumPy, so the rate is the peer's best case).

Prints one JSON object: per world the steps per second of the stepping alone
(the model built beforehand), the steps, and the distance the base moved
along x (m).

Usage: mujoco_hexapod.py URDF [--seconds S] [--start S]
"""
import argparse
import json
import math
import os
import struct
import sys
import time
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

ALPHA, FRICTION, DENSITY, G = 35.0, 0.40, 1480.0, 9.81  # worlds/hexapod.toml
K = ALPHA * FRICTION * DENSITY * G  # N/m^3
STIFFNESS, DAMPING = 20.0, 0.5  # N m/rad, N m s/rad
SWEEP, DUTY, PERIOD = math.radians(60.0), 0.5, 1.0
TRIPOD_A = ("hip_lf", "hip_rm", "hip_lh")


def buehler(p, sweep, duty):
    """Angle (rad, unwrapped) and rate (rad per cycle) of the Buehler clock at
    phase p: sandsim_urdf::controllers::buehler."""
    q = p + duty / 2.0
    turns = math.floor(q)
    f = q - turns
    if f < duty:
        angle, rate = -sweep / 2.0 + sweep * f / duty, sweep / duty
    else:
        swing = 2.0 * math.pi - sweep
        angle = sweep / 2.0 + swing * (f - duty) / (1.0 - duty)
        rate = swing / (1.0 - duty)
    return turns * 2.0 * math.pi + angle, rate


def read_stl(path):
    """Binary STL: (F, 3, 3) vertices, m."""
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack_from("<I", data, 80)
    rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                        count=n, offset=84)
    return rec["v"].astype(np.float64)


def mjcf(urdf_path, world, height):
    """The URDF as MJCF for one of the three worlds."""
    root = ET.parse(urdf_path).getroot()
    folder = os.path.dirname(os.path.abspath(urdf_path))
    links = {l.get("name"): l for l in root.findall("link")}
    joints = root.findall("joint")
    meshes = {}

    def inertial(link):
        i = link.find("inertial")
        pos = i.find("origin").get("xyz")
        m = i.find("mass").get("value")
        t = i.find("inertia").attrib
        full = " ".join(t[k] for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))
        return f'<inertial pos="{pos}" mass="{m}" fullinertia="{full}"/>'

    contact = 'contype="1" conaffinity="1"' if world == "rigid" else 'contype="0" conaffinity="0"'

    def geoms(link):
        out = []
        for c in link.findall("collision"):
            g = c.find("geometry")
            box, mesh = g.find("box"), g.find("mesh")
            if box is not None:
                half = " ".join(str(float(x) / 2) for x in box.get("size").split())
                out.append(f'<geom type="box" size="{half}" {contact}/>')
            elif mesh is not None:
                name = os.path.basename(mesh.get("filename"))
                meshes[name] = os.path.join(folder, name)
                out.append(f'<geom type="mesh" mesh="{name[:-4]}" {contact}/>')
        return "".join(out)

    base = next(n for n in links if not any(j.find("child").get("link") == n for j in joints))
    legs = []
    for j in joints:
        child = links[j.find("child").get("link")]
        legs.append(
            f'<body name="{child.get("name")}" pos="{j.find("origin").get("xyz")}">'
            f'<joint name="{j.get("name")}" type="hinge" axis="{j.find("axis").get("xyz")}"/>'
            f"{inertial(child)}{geoms(child)}</body>"
        )
    # A position servo with damping on (v_ref - v): kp (ctrl - q) - kv v with
    # ctrl = q_ref + (kv / kp) v_ref.
    actuators = "".join(
        f'<general joint="{j.get("name")}" gaintype="fixed" biastype="affine" gainprm="{STIFFNESS}" biasprm="0 {-STIFFNESS} {-DAMPING}" '
        f'forcelimited="true" forcerange="-15 15"/>'
        for j in joints
    )
    gravity = "0 0 -0.001" if world == "floating" else "0 0 -9.81"
    floor = '<geom type="plane" size="20 20 0.1" contype="1" conaffinity="1"/>' if world == "rigid" else ""
    assets = "".join(f'<mesh name="{n[:-4]}" file="{p}"/>' for n, p in meshes.items())
    return (
        f'<mujoco model="hexapod"><compiler angle="radian"/>'
        f'<option timestep="0.001" gravity="{gravity}" integrator="implicitfast"/>'
        f"<asset>{assets}</asset><worldbody>{floor}"
        f'<body name="{base}" pos="0 0 {height}"><freejoint/>{inertial(links[base])}{geoms(links[base])}'
        f'{"".join(legs)}</body></worldbody><actuator>{actuators}</actuator></mujoco>'
    ), [j.get("name") for j in joints], [j.find("child").get("link") for j in joints], meshes


def run(urdf, world, seconds, start):
    height = 5.0 if world == "floating" else 0.16
    xml, joint_names, leg_names, meshes = mjcf(urdf, world, height)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    dt = model.opt.timestep
    steps = int(round(seconds / dt))
    offset = [0.0 if n in TRIPOD_A else 0.5 for n in joint_names]
    legs = np.array([model.body(n).id for n in leg_names])
    # The legs' facets, link frame: centroids, areas, outward unit normals.
    tri = read_stl(next(iter(meshes.values())))
    centroid = tri.mean(axis=1)
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    normal = cross / (2.0 * area[:, None])
    base = model.body(1).id
    root = model.body_rootid[base]
    mujoco.mj_forward(model, data)
    x0 = data.xpos[base][0]
    began = time.perf_counter()
    for k in range(steps):
        t = k * dt
        for i in range(len(joint_names)):
            if t < start:
                q_ref, v_ref = 0.0, 0.0
            else:
                angle, rate = buehler((t - start) / PERIOD + offset[i], SWEEP, DUTY)
                q_ref, v_ref = angle, rate / PERIOD
            data.ctrl[i] = q_ref + DAMPING / STIFFNESS * v_ref
        if world == "sand":
            rot = data.xmat[legs].reshape(-1, 3, 3)  # world from link
            c = data.xpos[legs][:, None, :] + centroid @ rot.transpose(0, 2, 1)
            n = normal @ rot.transpose(0, 2, 1)
            # cvel: angular and linear velocity (world frame) of each body
            # at the robot's subtree centre of mass.
            w, v = data.cvel[legs, None, :3], data.cvel[legs, None, 3:]
            u = v + np.cross(w, c - data.subtree_com[root])
            depth = -c[:, :, 2]  # the surface at z = 0
            on = (depth > 0.0) & ((n * u).sum(axis=2) > 0.0)
            df = -(K * np.where(on, depth, 0.0) * area)[:, :, None] * n
            data.xfrc_applied[legs, :3] = df.sum(axis=1)
            data.xfrc_applied[legs, 3:] = np.cross(c - data.xipos[legs][:, None, :], df).sum(axis=1)
        mujoco.mj_step(model, data)
    wall = time.perf_counter() - began
    return {
        "steps_per_second": steps / wall,
        "steps": steps,
        "distance": float(data.xpos[base][0] - x0),
        "finite": bool(np.isfinite(data.qpos).all()),
    }


def main():
    p = argparse.ArgumentParser()
    p.add_argument("urdf")
    p.add_argument("--seconds", type=float, default=2.0)
    p.add_argument("--start", type=float, default=0.0)
    a = p.parse_args()
    out = {w: run(a.urdf, w, a.seconds, a.start) for w in ("floating", "rigid", "sand")}
    out["mujoco"] = mujoco.__version__
    json.dump(out, sys.stdout)
    print()


if __name__ == "__main__":
    main()
