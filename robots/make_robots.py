#!/usr/bin/env python3
"""Writes the example robots: their URDF files and mesh files (binary STL,
metres, outward-wound, closed). The files are committed; this script is how
they were made (change a number here, run it, commit the result).

    python3 robots/make_robots.py

- hexapod/c_leg.stl: an RHex C-leg, a half ring swept from the hip (the link
  origin) down to the tip 2 r below it, bulging backwards (-x). Centre-line radius
  8 cm, 5 cm wide (y), 1.2 cm thick; 100 segments: 804 facets (docs/robots.md:
  against 250 segments the default world's distance differs by 0.2 %).
- burrower/cone_probe.stl: a 30-degree cone tip (radius 1.5 cm) on a 35 cm
  shaft; the tip at z = -0.35 m, the top face at the link origin; 48-gon.
- probes/cone_30.stl: the paper's 30-degree cone, height 5 cm, apex at
  z = -2.5 cm pointing down, base at +2.5 cm (sandsim's cone frame), 96-gon.

URDFs: hexapod/hexapod.urdf (RHex-style, 5.0 kg), quadruped/quadruped.urdf
(2.32 kg, capsule shanks as rounded feet), burrower/burrower.urdf (a pad on
the sand driving a cone-tipped probe down a prismatic ram), probes/*_probe.urdf (the
paper's sphere, cylinder and cone on a vertical slide).
"""
import math
import struct
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def signed_volume(vertices, triangles):
    v = 0.0
    for a, b, c in triangles:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = vertices[a], vertices[b], vertices[c]
        v += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6.0
    return v


def write_stl(path, title, vertices, triangles):
    if signed_volume(vertices, triangles) < 0:
        triangles = [(a, c, b) for a, b, c in triangles]
    assert signed_volume(vertices, triangles) > 0
    with open(path, "wb") as f:
        f.write(title.encode()[:80].ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for a, b, c in triangles:
            pa, pb, pc = vertices[a], vertices[b], vertices[c]
            u = [pb[i] - pa[i] for i in range(3)]
            w = [pc[i] - pa[i] for i in range(3)]
            n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
            m = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write(struct.pack("<3f", *[x / m for x in n]))
            for p in (pa, pb, pc):
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")
    print(f"{path}: {len(triangles)} facets")


def c_leg(radius=0.08, width=0.05, thickness=0.012, segments=100):
    vertices, triangles = [], []
    # Cross-section corners (radial offset, y), counter-clockwise.
    corners = [(-thickness / 2, -width / 2), (thickness / 2, -width / 2),
               (thickness / 2, width / 2), (-thickness / 2, width / 2)]
    for k in range(segments + 1):
        phi = math.pi * k / segments
        for dr, y in corners:
            rho = radius + dr
            vertices.append((-rho * math.sin(phi), y, -radius + rho * math.cos(phi)))
    for k in range(segments):
        for j in range(4):
            a, b = 4 * k + j, 4 * k + (j + 1) % 4
            c, d = a + 4, b + 4
            triangles += [(a, b, d), (a, d, c)]
    last = 4 * segments
    triangles += [(0, 2, 1), (0, 3, 2), (last, last + 1, last + 2), (last, last + 2, last + 3)]
    return vertices, triangles


def cone_on_shaft(radius, half_angle_deg, length, sides):
    """Cone tip at z = -length, shaft up to a flat top at z = 0."""
    cone = radius / math.tan(math.radians(half_angle_deg))
    vertices = [(0.0, 0.0, -length)]
    rings = [-length + cone, 0.0]
    for z in rings:
        for k in range(sides):
            t = 2 * math.pi * k / sides
            vertices.append((radius * math.cos(t), radius * math.sin(t), z))
    top = len(vertices)
    vertices.append((0.0, 0.0, 0.0))
    triangles = []
    for k in range(sides):
        a, b = 1 + k, 1 + (k + 1) % sides
        triangles.append((0, b, a))
        c, d = a + sides, b + sides
        triangles += [(a, b, d), (a, d, c)]
        triangles.append((top, c, d))
    return vertices, triangles


def cone(height, half_angle_deg, sides):
    """Apex at z = -height/2 pointing down, base at +height/2 (sandsim's cone frame)."""
    radius = height * math.tan(math.radians(half_angle_deg))
    vertices = [(0.0, 0.0, -height / 2)]
    for k in range(sides):
        t = 2 * math.pi * k / sides
        vertices.append((radius * math.cos(t), radius * math.sin(t), height / 2))
    centre = len(vertices)
    vertices.append((0.0, 0.0, height / 2))
    triangles = []
    for k in range(sides):
        a, b = 1 + k, 1 + (k + 1) % sides
        triangles += [(0, b, a), (centre, a, b)]
    return vertices, triangles


def inertial(mass, ixx, iyy, izz, xyz=(0, 0, 0)):
    x, y, z = xyz
    return (f'    <inertial>\n      <origin xyz="{x:g} {y:g} {z:g}"/>\n      <mass value="{mass:g}"/>\n'
            f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>\n'
            f'    </inertial>\n')


def box_inertial(mass, sx, sy, sz):
    return inertial(mass, mass / 12 * (sy * sy + sz * sz), mass / 12 * (sx * sx + sz * sz),
                    mass / 12 * (sx * sx + sy * sy))


def geometry(tag, text, xyz=(0, 0, 0)):
    x, y, z = xyz
    return (f'    <{tag}>\n      <origin xyz="{x:g} {y:g} {z:g}"/>\n'
            f'      <geometry>{text}</geometry>\n    </{tag}>\n')


def link(name, body):
    return f'  <link name="{name}">\n{body}  </link>\n'


def joint(name, kind, parent, child, xyz, axis, limit):
    x, y, z = xyz
    ax, ay, az = axis
    return (f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{x:g} {y:g} {z:g}"/>\n'
            f'    <axis xyz="{ax:g} {ay:g} {az:g}"/>\n    <limit {limit}/>\n  </joint>\n')


def write_urdf(path, name, comment, parts):
    with open(path, "w") as f:
        f.write(f'<?xml version="1.0"?>\n<!-- {comment}\n     Written by robots/make_robots.py. -->\n')
        f.write(f'<robot name="{name}">\n' + "".join(parts) + '</robot>\n')
    print(f"{path}")


def hexapod():
    size = (0.5, 0.2, 0.06)
    box = f'<box size="{size[0]:g} {size[1]:g} {size[2]:g}"/>'
    parts = [link("base", box_inertial(4.4, *size) + geometry("visual", box) + geometry("collision", box))]
    leg_mesh = '<mesh filename="package://hexapod/c_leg.stl"/>'
    # A half ring of mass 0.1 kg: centre of mass 2r/pi behind the chord.
    r = 0.08
    for side, y in (("l", 0.125), ("r", -0.125)):
        for pos, x in (("f", 0.2), ("m", 0.0), ("h", -0.2)):
            leg = f"leg_{side}{pos}"
            parts.append(link(leg, inertial(0.1, 3.2e-4, 6.4e-4, 3.2e-4, (-2 * r / math.pi, 0, -r))
                              + geometry("visual", leg_mesh) + geometry("collision", leg_mesh)))
            parts.append(joint(f"hip_{side}{pos}", "continuous", "base", leg, (x, y, 0), (0, 1, 0),
                               'effort="15" velocity="12"'))
    write_urdf(os.path.join(HERE, "hexapod/hexapod.urdf"), "hexapod",
               "An RHex-style hexapod: a 0.5 x 0.2 x 0.06 m body (4.4 kg) on six C-shaped legs\n"
               "     (0.1 kg each) that turn continuously about hips on the body's sides (y axis).\n"
               "     A leg hangs down at angle 0; a positive turn sweeps its tip backwards.", parts)


def quadruped():
    size = (0.3, 0.16, 0.06)
    box = f'<box size="{size[0]:g} {size[1]:g} {size[2]:g}"/>'
    parts = [link("base", box_inertial(1.6, *size) + geometry("visual", box) + geometry("collision", box))]
    thigh = '<cylinder radius="0.012" length="0.1"/>'
    shank = '<capsule radius="0.02" length="0.08"/>'
    for leg, (x, y) in (("lf", (0.12, 0.1)), ("rf", (0.12, -0.1)), ("lh", (-0.12, 0.1)), ("rh", (-0.12, -0.1))):
        parts.append(link(f"thigh_{leg}", inertial(0.1, 8.7e-5, 8.7e-5, 7.2e-6, (0, 0, -0.05))
                          + geometry("visual", thigh, (0, 0, -0.05)) + geometry("collision", thigh, (0, 0, -0.05))))
        parts.append(joint(f"hip_{leg}", "revolute", "base", f"thigh_{leg}", (x, y, -0.03), (0, 1, 0),
                           'lower="-1.0" upper="1.0" effort="6" velocity="10"'))
        parts.append(link(f"shank_{leg}", inertial(0.08, 1.0e-4, 1.0e-4, 1.6e-5, (0, 0, -0.06))
                          + geometry("visual", shank, (0, 0, -0.06)) + geometry("collision", shank, (0, 0, -0.06))))
        parts.append(joint(f"knee_{leg}", "revolute", f"thigh_{leg}", f"shank_{leg}", (0, 0, -0.1), (0, 1, 0),
                           'lower="-2.0" upper="2.0" effort="4" velocity="10"'))
    write_urdf(os.path.join(HERE, "quadruped/quadruped.urdf"), "quadruped",
               "A small quadruped: a 0.3 x 0.16 x 0.06 m body (1.6 kg), four legs of a hip and a knee\n"
               "     pitching about y, thighs 10 cm, shanks capsules of radius 2 cm (rounded feet, 12 cm\n"
               "     from knee to sole). 2.32 kg in all.", parts)


def burrower():
    rig = '<box size="0.2 0.2 0.04"/>'
    probe = '<mesh filename="package://burrower/cone_probe.stl"/>'
    parts = [link("rig", box_inertial(5.0, 0.2, 0.2, 0.04) + geometry("visual", rig) + geometry("collision", rig)),
             link("probe", inertial(0.3, 3.1e-3, 3.1e-3, 3.4e-5, (0, 0, -0.175))
                  + geometry("visual", probe) + geometry("collision", probe)),
             joint("ram", "prismatic", "rig", "probe", (0, 0, 0.33), (0, 0, -1),
                   'lower="0" upper="0.4" effort="40" velocity="0.2"')]
    write_urdf(os.path.join(HERE, "burrower/burrower.urdf"), "burrower",
               "A burrowing robot: a 0.2 x 0.2 m pad (5 kg) standing on the sand is the anchor\n"
               "     against which a prismatic ram (positive = down, 0.4 m stroke, 40 N, 0.2 m/s) drives\n"
               "     a cone-tipped probe (0.3 kg, 35 cm long, radius 1.5 cm, 30-degree tip) down through\n"
               "     it. At ram position 0 the tip is flush with the pad's bottom (z = -0.02 m).",
               parts)


def probes():
    shapes = {
        "sphere": ('<sphere radius="0.0254"/>', 0.5),
        "cylinder": ('<cylinder radius="0.0127" length="0.1"/>', 0.2),
        "cone": ('<mesh filename="package://probes/cone_30.stl"/>', 0.2),
    }
    for name, (shape, mass) in shapes.items():
        rig = '<box size="0.1 0.1 0.02"/>'
        parts = [link("rig", box_inertial(1.0, 0.1, 0.1, 0.02) + geometry("collision", rig)),
                 link("probe", inertial(mass, 1e-5, 1e-5, 1e-5) + geometry("visual", shape) + geometry("collision", shape)),
                 joint("lower", "prismatic", "rig", "probe", (0, 0, -0.1), (0, 0, -1),
                       'lower="0" upper="0.3" effort="200" velocity="0.1"')]
        write_urdf(os.path.join(HERE, f"probes/{name}_probe.urdf"), f"{name}_probe",
                   f"The paper's {name} on a vertical slide (positive = down) 10 cm below a rig:\n"
                   f"     lower it at constant speed to measure F(z).", parts)


if __name__ == "__main__":
    hexapod()
    quadruped()
    burrower()
    probes()
    write_stl(os.path.join(HERE, "hexapod/c_leg.stl"), "sandsim RHex C-leg r 8 cm", *c_leg())
    write_stl(os.path.join(HERE, "burrower/cone_probe.stl"), "sandsim cone-tipped probe",
              *cone_on_shaft(0.015, 30.0, 0.35, 48))
    write_stl(os.path.join(HERE, "probes/cone_30.stl"), "sandsim 30 deg cone, h 5 cm",
              *cone(0.05, 30.0, 96))
