#!/usr/bin/env python3
"""Writes datasets/hands/dlr-hit-ii.urdf and allegro-v4.urdf from the hand facts (sources cited
in the generated files), so the five DLR/HIT II fingers stay consistent and computed angles keep
full double precision.

Usage: tools/gen_hand_urdfs.py [OUTPUT_DIR]   (default: datasets/hands beside this script)"""
import math
import sys

import os

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "datasets", "hands")


def fmt(x):
    if x == 0:
        return "0"
    # The shortest decimal for values that are decimal numbers up to rounding (unit
    # conversions); full double precision for computed ones (angles, inertias).
    x = float(x)
    short = "%.12g" % x
    if abs(float(short) - x) <= 4e-16 * abs(x):
        return short
    return repr(x)


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def inv3(m):
    a, b, c = m[0]
    d, e, f = m[1]
    g, h, i = m[2]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def orthonormalise(m):
    # Polar factor by the Newton iteration R <- (R + R^-T) / 2 (the nearest rotation).
    r = [row[:] for row in m]
    for _ in range(60):
        it = transpose(inv3(r))
        r = [[0.5 * (r[i][j] + it[i][j]) for j in range(3)] for i in range(3)]
    return r


def rpy_of(r):
    # R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention.
    if abs(r[2][0]) > 1.0 - 1e-12:
        pitch = -math.copysign(math.pi / 2, r[2][0])
        yaw = 0.0
        if r[2][0] > 0:  # pitch = -pi/2: R = [0 -s -c; 0 c -s; 1 0 0] with roll r
            roll = math.atan2(-r[0][1], r[1][1])
        else:            # pitch = +pi/2: R = [0 s c; 0 c -s; -1 0 0]
            roll = math.atan2(r[0][1], r[1][1])
        return roll, pitch, yaw
    roll = math.atan2(r[2][1], r[2][2])
    pitch = math.asin(-r[2][0])
    yaw = math.atan2(r[1][0], r[0][0])
    return roll, pitch, yaw


def rot_rpy(roll, pitch, yaw):
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rx = [[1, 0, 0], [0, cr, -sr], [0, sr, cr]]
    ry = [[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]
    rz = [[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]
    return mat_mul(rz, mat_mul(ry, rx))


def max_diff(a, b):
    return max(abs(a[i][j] - b[i][j]) for i in range(3) for j in range(3))


def box_inertia(m, sx, sy, sz):
    return (m / 12.0 * (sy * sy + sz * sz), m / 12.0 * (sx * sx + sz * sz),
            m / 12.0 * (sx * sx + sy * sy))


def inertial(indent, mass, com, inertia, comment):
    ixx, ixy, ixz, iyy, iyz, izz = inertia
    p = " " * indent
    return (f"{p}<inertial>\n"
            f"{p}  <!-- {comment} -->\n"
            f"{p}  <origin xyz=\"{fmt(com[0])} {fmt(com[1])} {fmt(com[2])}\" rpy=\"0 0 0\"/>\n"
            f"{p}  <mass value=\"{fmt(mass)}\"/>\n"
            f"{p}  <inertia ixx=\"{fmt(ixx)}\" ixy=\"{fmt(ixy)}\" ixz=\"{fmt(ixz)}\" "
            f"iyy=\"{fmt(iyy)}\" iyz=\"{fmt(iyz)}\" izz=\"{fmt(izz)}\"/>\n"
            f"{p}</inertial>\n")


# ------------------------------------------------------------------------------------------
# DLR/HIT Hand II
# ------------------------------------------------------------------------------------------
DLR_BASES = [
    ("thumb", [[0.429051, -0.571047, -0.699872], [0.187173, 0.814200, -0.549586],
               [0.883675, 0.104803, 0.456218]], ("0.062569057", "0.044544548", "0.080044647")),
    ("index", [[0, -0.087156, 0.996195], [0, -0.996195, -0.087156], [1, 0, 0]],
     ("-0.002529881", "0.036800135", "0.108743545")),
    ("middle", [[0, 0, 1], [0, -1, 0], [1, 0, 0]], ("-0.0037", "0.01", "0.119043545")),
    ("ring", [[0, 0.087156, 0.996195], [0, -0.996195, 0.087156], [1, 0, 0]],
     ("-0.002529881", "-0.016800135", "0.114043545")),
    ("little", [[0, 0.173648, 0.984808], [0, -0.984808, 0.173648], [1, 0, 0]],
     ("0.000971571", "-0.043396306", "0.095043545")),
]

DEG = math.pi / 180.0
# CAD mass properties [DH] p.7-9 (kg; mm; kg mm^2 upper triangle xx xy xz / yy yz / zz).
DLR_CAD = {
    1: ("proximal", 0.044370598, (30.1645, -1.0131, 0.5081),
        (4.5023, -0.4481, -0.2599, 8.6611, -0.0058, 10.1060), "[DH] p.7"),
    2: ("medial", 0.027110192, (5.7272, -1.6164, -1.1568),
        (2.1829, 0.1551, -0.0360, 3.2900, 0.0076, 3.4692), "[DH] p.8"),
    3: ("distal", 0.018179709, (-0.8335, 6.1008, 1.7728),
        (1.8529, 0.0660, -0.0276, 0.7762, 0.1918, 1.8946), "[DH] p.9"),
}
DLR_LINK0_MASS = 0.005
DLR_LINK0_I = 2e-7  # solid sphere r = 10 mm, 5 g: 2/5 m r^2 = 2e-7 kg m^2
DLR_TIP_R = 0.0093
DLR_FINGER_R = 0.009  # link cylinders [estimate]
DLR_VEL = 2 * math.pi  # [estimate] 360 deg/s, the DLR Hand II data-sheet figure
# Lower limit of the flexion joints j1, j2 (= j3): 0, the straight finger, as in the other public
# models (hands.md: "Other public models use 0...85 deg, 0...65 deg"), not the 5 deg printed in
# [DH]. The paper's hand opens 120 mm between the thumb and the fingers (Chen, Ott and Lii, sec. 4);
# in this model the thumb and index fingertip frames are 120.65 mm apart only with every joint at
# 0 (the straight, fully open hand); at the 5 deg lower limits they are 91.8 mm apart (108 mm
# with thumb and index abducted apart by 15 deg each), so the [DH] limits contradict the paper.
DLR_FLEX_LOWER = 0.0
DLR_FLEX_LIMIT_SRC = "0..%d deg (not [DH]'s 5 deg lower limit: see the header)"

PALM_MASS = 1.15
PALM_BOX = (0.035, 0.105, 0.085)
PALM_CENTRE = (-0.0125, -0.0025, 0.0425)
MOUNT_BOX = (0.04, 0.025, 0.025)
MOUNT_CENTRE = (0.025, 0.042, 0.068)


def dlr():
    o = []
    o.append("""<?xml version="1.0"?>
<!--
  DLR/HIT Hand II, right hand: the hand of Chen, Ott and Lii's virtual-spring grasp paper.
  Written for vsgrasp from the numbers in shared/reference/hands.md; every number says where it
  comes from:
    [DH]   "DH parameters and dynamics of HIT hand II" sheet (HIT, 2010/2011)
    [IROS] Liu et al., "Multisensory five-finger dexterous hand: The DLR/HIT Hand II", IROS 2008
    estimate   chosen here, with the reasoning next to it.
  Units: metres, radians, kilograms (CAD values converted from mm and kg mm^2).

  Structure [IROS]: five identical fingers on a rigid palm (no palm DOF); per finger four joints
  and three actuated coordinates, the distal joint j3 coupled 1:1 to j2 (a steel wire), so the
  hand has 20 joints and 15 actuated coordinates.

  Kinematics [DH] p.2, modified (Craig) DH: frame i follows frame i-1 by
      T_i = Rx(alpha) Tx(a) Rz(theta_i + phi) Tz(D),
  frames 0..3 being the joints j0 (abduction), j1 (flexion), j2, j3 and frame 4 the fingertip.
  Since Rz(theta) commutes with Rz(phi) and Tz(D), T_i = [Rx(alpha) Tx(a) Rz(phi) Tz(D)] Rz(theta_i):
  each joint's <origin> is the bracket (xyz = (a, -D sin alpha, D cos alpha), R = Rx(alpha) Rz(phi))
  and its axis is z, so the URDF link <finger>_link<i> frame IS DH frame i at every joint angle,
  and the fixed joint to <finger>_tip gives DH frame 4. At theta = 0 the finger is straight,
  105 mm from the finger base to the fingertip frame, along the finger base x axis.

  Finger base transforms [DH] p.3-4 (hand base -> finger base, the rotation rows given to 6
  decimals): the translation is used as printed; the rotation is the nearest rotation matrix
  (polar factor) of the printed rows, written as rpy with full double precision.

  Fingertip: the link <finger>_tip (DH frame 4, z along the distal link axis pointing out of the
  finger) carries the contact sphere <collision name="fingertip">, radius 9.3 mm fitted to the
  21 x 24 mm rounded cap (estimate from a public fingertip mesh, hands.md), centred on the distal
  axis 9.3 mm short of the fingertip frame, so the apex of the cap is the DH fingertip point.
  The tip link has no mass of its own (the CAD distal link includes the fingertip).

  Masses: links 1-3 from CAD [DH] p.7-9, given in the link's DH frame, which is the URDF link
  frame here. Link 0 (between j0 and j1, same origin) is the small universal-joint cross piece:
  5 g with the inertia of a 10 mm solid sphere, an estimate (a simulator needs a non-zero mass
  there). Palm 1.15 kg (hands.md: "about 1.15 kg"), inertia of a uniform box of the palm's
  collision box, an estimate. Note: 1.15 kg + 5 fingers x 0.0947 kg = 1.62 kg, more than the
  "about 1.5 kg" of [IROS]; the palm figure is kept as hands.md gives it.

  Joint limits: abduction j0 -15..+15 deg [DH]; flexion j1 0..85 deg, j2 = j3 0..65 deg. [DH]
  prints 5..85 and 5..65 deg; the lower limits here are 0 (the straight finger), as in the other
  public models of this hand, because the paper's hand opens 120 mm between thumb and fingers
  (Chen, Ott and Lii, sec. 4) and this model reaches that only with the fingers straight: the
  thumb and index fingertip frames are 120.65 mm apart with every joint at 0, but 91.8 mm at
  the 5 deg lower limits (108 mm with thumb and index abducted apart by 15 deg each).

  Effort limits: derived from the 10 N fingertip force [IROS] times the lever arms, about
  1.15 N m (base joints j0, j1), 0.6 N m (proximal joint j2), 0.35 N m (distal joint j3):
  estimates. Velocity limits: estimate, 360 deg/s (the DLR Hand II data sheet's joint speed;
  no figure was found for the DLR/HIT II).

  Collision primitives other than the fingertip spheres are estimates: a palm box, a box for the
  thumb mount, one cylinder (r = 9 mm) per finger link 1-3, leaving 5 mm gaps at the joints.
-->
<robot name="dlr-hit-ii">
""")
    # Palm.
    ixx, iyy, izz = box_inertia(PALM_MASS, *PALM_BOX)
    o.append("  <link name=\"palm\">\n")
    o.append(inertial(4, PALM_MASS, PALM_CENTRE, (ixx, 0, 0, iyy, 0, izz),
                      "estimate: 1.15 kg (hands.md), uniform box "
                      f"{PALM_BOX[0] * 1e3:g} x {PALM_BOX[1] * 1e3:g} x {PALM_BOX[2] * 1e3:g} mm "
                      "at the palm collision box"))
    o.append("    <collision name=\"palm\">\n"
             "      <!-- estimate: palm block below the finger bases (z 0..85 mm), inner face at "
             "x = +5 mm (fingers flex towards +x) -->\n"
             f"      <origin xyz=\"{fmt(PALM_CENTRE[0])} {fmt(PALM_CENTRE[1])} {fmt(PALM_CENTRE[2])}\" rpy=\"0 0 0\"/>\n"
             f"      <geometry><box size=\"{fmt(PALM_BOX[0])} {fmt(PALM_BOX[1])} {fmt(PALM_BOX[2])}\"/></geometry>\n"
             "    </collision>\n")
    o.append("    <collision name=\"thumb_mount\">\n"
             "      <!-- estimate: bracket from the palm's inner face towards the thumb base -->\n"
             f"      <origin xyz=\"{fmt(MOUNT_CENTRE[0])} {fmt(MOUNT_CENTRE[1])} {fmt(MOUNT_CENTRE[2])}\" rpy=\"0 0 0\"/>\n"
             f"      <geometry><box size=\"{fmt(MOUNT_BOX[0])} {fmt(MOUNT_BOX[1])} {fmt(MOUNT_BOX[2])}\"/></geometry>\n"
             "    </collision>\n")
    o.append("  </link>\n")

    half_pi = math.pi / 2
    for name, R, p in DLR_BASES:
        Ro = orthonormalise(R)
        rpy = rpy_of(Ro)
        assert max_diff(rot_rpy(*rpy), Ro) < 1e-15, name
        assert max_diff(Ro, R) < 2e-6, (name, max_diff(Ro, R))
        o.append(f"\n  <!-- ===================== {name} ===================== -->\n")
        # j0
        o.append(f"""  <joint name="{name}_j0" type="revolute">
    <!-- abduction, DH frame 0 (D = a = alpha = phi = 0) [DH] p.2 -->
    <parent link="palm"/>
    <child link="{name}_link0"/>
    <!-- finger base [DH] p.3-4: p as printed; rpy of the orthonormalised rotation rows -->
    <origin xyz="{p[0]} {p[1]} {p[2]}" rpy="{fmt(rpy[0])} {fmt(rpy[1])} {fmt(rpy[2])}"/>
    <axis xyz="0 0 1"/>
    <!-- limits -15..+15 deg [DH]; effort 1.15 N m estimate (base); velocity estimate -->
    <limit lower="{fmt(-15 * DEG)}" upper="{fmt(15 * DEG)}" effort="1.15" velocity="{fmt(DLR_VEL)}"/>
  </joint>
  <link name="{name}_link0">
""")
        o.append(inertial(4, DLR_LINK0_MASS, (0, 0, 0),
                          (DLR_LINK0_I, 0, 0, DLR_LINK0_I, 0, DLR_LINK0_I),
                          "estimate: 5 g cross piece between j0 and j1 (same origin), inertia of "
                          "a 10 mm solid sphere; no collision geometry (it sits inside the "
                          "finger base)"))
        o.append("  </link>\n")
        joints = [
            (1, f"{name}_link0", "0 0 0", f"{fmt(half_pi)} 0 0",
             "flexion, DH frame 1: alpha = pi/2 [DH] p.2",
             fmt(DLR_FLEX_LOWER), fmt(85 * DEG), DLR_FLEX_LIMIT_SRC % 85, "1.15", "base", None),
            (2, f"{name}_link1", "0.055 0 0", "0 0 0",
             "DH frame 2: a = 55 mm (proximal link) [DH] p.2",
             fmt(DLR_FLEX_LOWER), fmt(65 * DEG), DLR_FLEX_LIMIT_SRC % 65, "0.6", "proximal", None),
            (3, f"{name}_link2", "0.025 0 0", f"0 0 {fmt(-half_pi)}",
             "DH frame 3: a = 25 mm (medial link), phi = -pi/2 [DH] p.2",
             fmt(DLR_FLEX_LOWER), fmt(65 * DEG), DLR_FLEX_LIMIT_SRC % 65 + ", = j2", "0.35",
             "distal", f"{name}_j2"),
        ]
        for (i, parent, xyz, rpy_s, what, lo, up, lim_src, effort, effort_what, mimic) in joints:
            o.append(f"  <joint name=\"{name}_j{i}\" type=\"revolute\">\n"
                     f"    <!-- {what} -->\n"
                     f"    <parent link=\"{parent}\"/>\n"
                     f"    <child link=\"{name}_link{i}\"/>\n"
                     f"    <origin xyz=\"{xyz}\" rpy=\"{rpy_s}\"/>\n"
                     "    <axis xyz=\"0 0 1\"/>\n")
            if mimic:
                o.append("    <!-- coupled 1:1 to j2 by a steel wire [IROS] -->\n"
                         f"    <mimic joint=\"{mimic}\" multiplier=\"1\" offset=\"0\"/>\n")
            o.append(f"    <!-- limits {lim_src}; effort {effort} N m estimate ({effort_what}); "
                     "velocity estimate -->\n"
                     f"    <limit lower=\"{lo}\" upper=\"{up}\" effort=\"{effort}\" "
                     f"velocity=\"{fmt(DLR_VEL)}\"/>\n"
                     "  </joint>\n")
            link_what, m, com, I, src = DLR_CAD[i]
            o.append(f"  <link name=\"{name}_link{i}\">\n")
            o.append(inertial(4, m, [c * 1e-3 for c in com], [v * 1e-6 for v in I],
                              f"CAD {link_what} link {src}, in DH frame {i} = this link frame: "
                              f"mass {m} kg, CoM {com[0]}, {com[1]}, {com[2]} mm, inertia about "
                              f"the CoM {I[0]} {I[1]} {I[2]} / {I[3]} {I[4]} / {I[5]} kg mm^2"))
            if i == 1:
                o.append("    <collision name=\"proximal\">\n"
                         "      <!-- estimate: r 9 mm along x, 5..50 mm of the 55 mm link -->\n"
                         f"      <origin xyz=\"0.0275 0 0\" rpy=\"0 {fmt(half_pi)} 0\"/>\n"
                         f"      <geometry><cylinder radius=\"{fmt(DLR_FINGER_R)}\" length=\"0.045\"/></geometry>\n"
                         "    </collision>\n")
            elif i == 2:
                o.append("    <collision name=\"medial\">\n"
                         "      <!-- estimate: r 9 mm along x, 5..20 mm of the 25 mm link -->\n"
                         f"      <origin xyz=\"0.0125 0 0\" rpy=\"0 {fmt(half_pi)} 0\"/>\n"
                         f"      <geometry><cylinder radius=\"{fmt(DLR_FINGER_R)}\" length=\"0.015\"/></geometry>\n"
                         "    </collision>\n")
            else:
                o.append("    <collision name=\"distal\">\n"
                         "      <!-- estimate: r 9 mm along y (the distal link axis), from 3 mm to "
                         "the fingertip sphere centre at 15.7 mm -->\n"
                         f"      <origin xyz=\"0 0.00935 0\" rpy=\"{fmt(half_pi)} 0 0\"/>\n"
                         f"      <geometry><cylinder radius=\"{fmt(DLR_FINGER_R)}\" length=\"0.0127\"/></geometry>\n"
                         "    </collision>\n")
            o.append("  </link>\n")
        # Tip: frame 4: alpha = -pi/2, D = 25 mm, phi = pi: xyz (0, -D sin(alpha), D cos(alpha)),
        # R = Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi).
        r4 = mat_mul(rot_rpy(-half_pi, 0, 0), rot_rpy(0, 0, math.pi))
        assert max_diff(r4, rot_rpy(half_pi, 0, math.pi)) < 1e-15
        o.append(f"""  <joint name="{name}_tip_joint" type="fixed">
    <!-- DH frame 4 (fingertip): D = 25 mm, phi = pi, alpha = -pi/2 [DH] p.2;
         xyz = (a, -D sin(alpha), D cos(alpha)), Rx(-pi/2) Rz(pi) = rpy (pi/2, 0, pi) -->
    <parent link="{name}_link3"/>
    <child link="{name}_tip"/>
    <origin xyz="0 0.025 0" rpy="{fmt(half_pi)} 0 {fmt(math.pi)}"/>
  </joint>
  <link name="{name}_tip">
    <collision name="fingertip">
      <!-- contact sphere r 9.3 mm (estimate, hands.md), centre on the distal axis (tip z)
           9.3 mm short of the fingertip frame: the cap apex is the DH fingertip point -->
      <origin xyz="0 0 {fmt(-DLR_TIP_R)}" rpy="0 0 0"/>
      <geometry><sphere radius="{fmt(DLR_TIP_R)}"/></geometry>
    </collision>
  </link>
""")
    o.append("</robot>\n")
    return "".join(o)


# ------------------------------------------------------------------------------------------
# Allegro Hand V4
# ------------------------------------------------------------------------------------------
ALG_TOTAL = 1.20  # [MAN]
ALG_PUBLIC = {  # public v4 URDF masses [URDF]
    "palm": 0.4154,
    "finger": [0.0119, 0.065, 0.0355, 0.0096],
    "thumb": [0.0176, 0.0119, 0.038, 0.0388],
    "tip": 0.0168,
}
ALG_PUBLIC_SUM = (ALG_PUBLIC["palm"] + 3 * (sum(ALG_PUBLIC["finger"]) + ALG_PUBLIC["tip"])
                  + sum(ALG_PUBLIC["thumb"]) + ALG_PUBLIC["tip"])
ALG_SCALE = ALG_TOTAL / ALG_PUBLIC_SUM
ALG_TIP_R = 0.014  # [MAN] 28 mm wide tip
W, T = 0.0196, 0.0275  # link box cross-section [URDF]
FINGER_LEN = [0.0164, 0.054, 0.0384, 0.0267]      # [URDF]
THUMB_LEN = [None, 0.0177, 0.0514, 0.0423]        # [URDF]; link 12 has its own box
THUMB12_BOX = ((0.0358, 0.034, 0.0455), (-0.0179, 0.009, 0.0145))  # [URDF] collision box
PALM_BOX_A = ((0.0408, 0.113, 0.095), (-0.0093, 0.0, -0.0475))     # [URDF]
ALG_VEL = "7"  # [URDF]
ALG_EFFORT = "0.7"  # [MAN]


def allegro():
    o = []
    o.append(f"""<?xml version="1.0"?>
<!--
  Wonik Allegro Hand V4, right hand. Written for vsgrasp from the numbers in
  shared/reference/hands.md; every number says where it comes from:
    [MAN]  Allegro Hand User's Manual v4.0 / V4 User's Manual 1.1 (Wonik)
    [URDF] the public v4 URDF/xacro of the vendor's ROS packages and the MuJoCo model collection
    estimate   chosen here, with the reasoning next to it.
  Units: metres, radians, kilograms.

  Fingers: thumb, index, middle, ring (vsgrasp lists the thumb first, and so does this file);
  4 joints each, all actuated, 16 coordinates [MAN]. Joint names <finger>_j0..j3; each joint's comment gives its
  Allegro CAN bus joint number (index 0-3, middle 4-7, ring 8-11, thumb 12-15) [MAN].
  Joint origins, axes and limits: the public v4 URDF joint table [URDF]. Effort 0.7 N m per
  joint, the manual's maximum (0.9 N m is overdrive only) [MAN]. Velocity 7 rad/s [URDF].

  Masses: the public URDF link masses [URDF] (they sum to {ALG_PUBLIC_SUM:.4f} kg) scaled by
  1.20 / {ALG_PUBLIC_SUM:.4f} = {ALG_SCALE:.6f} to the manual's total of 1.20 kg [MAN]. The public
  file puts every centre of mass at the link origin; its inertias are not used here. Instead
  each link is treated as a uniform box (the public collision boxes, 19.6 x 27.5 mm in
  cross-section along the link [URDF]): centre of mass at the box centre and box inertia, an
  estimate. The fingertip links keep the public tip mass, as a uniform sphere of the contact
  sphere's radius (estimate).

  Collision: palm box 40.8 x 113 x 95 mm at (-9.3, 0, -47.5) mm [URDF], the link boxes [URDF],
  and the contact spheres <collision name="fingertip"> of radius 14 mm (the v4 tip is 28 mm wide
  [MAN]; the public models use 12 mm) centred at the fingertip frames [URDF].
-->
<robot name="allegro-v4">
""")
    pm = ALG_PUBLIC["palm"] * ALG_SCALE
    size, centre = PALM_BOX_A
    ixx, iyy, izz = box_inertia(pm, *size)
    o.append("  <link name=\"palm\">\n")
    o.append(inertial(4, pm, centre, (ixx, 0, 0, iyy, 0, izz),
                      f"mass {ALG_PUBLIC['palm']} kg [URDF] x {ALG_SCALE:.6f}; uniform palm box "
                      "(estimate)"))
    o.append("    <collision name=\"palm\">\n"
             "      <!-- palm box 40.8 x 113 x 95 mm at (-9.3, 0, -47.5) mm [URDF] -->\n"
             f"      <origin xyz=\"{fmt(centre[0])} {fmt(centre[1])} {fmt(centre[2])}\" rpy=\"0 0 0\"/>\n"
             f"      <geometry><box size=\"{fmt(size[0])} {fmt(size[1])} {fmt(size[2])}\"/></geometry>\n"
             "    </collision>\n"
             "  </link>\n")

    fingers = [
        ("thumb", 12, "-0.0182 0.019333 -0.045987", "0 -1.65806279 -1.57079633", "thumb base"),
        ("index", 0, "0 0.0435 -0.001542", "-0.08726646 0 0", "index base, rolled -5 deg"),
        ("middle", 4, "0 0 0.0007", "0 0 0", "middle base"),
        ("ring", 8, "0 -0.0435 -0.001542", "0.08726646 0 0", "ring base, rolled +5 deg"),
    ]
    finger_limits = [("-0.47", "0.47"), ("-0.196", "1.61"), ("-0.174", "1.709"),
                     ("-0.227", "1.618")]
    thumb_limits = [("0.263", "1.396"), ("-0.105", "1.163"), ("-0.189", "1.644"),
                    ("-0.162", "1.719")]
    for name, bus0, xyz0, rpy0, what0 in fingers:
        thumb = name == "thumb"
        o.append(f"\n  <!-- ===================== {name} ===================== -->\n")
        limits = thumb_limits if thumb else finger_limits
        masses = ALG_PUBLIC["thumb"] if thumb else ALG_PUBLIC["finger"]
        lengths = THUMB_LEN if thumb else FINGER_LEN
        if thumb:
            specs = [(xyz0, rpy0, "-1 0 0", what0 + "; thumb rotation about -x"),
                     ("-0.027 0.005 0.0399", "0 0 0", "0 0 1", "j12 -> j13 offset"),
                     ("0 0 0.0177", "0 0 0", "0 1 0", "link 13, 17.7 mm"),
                     ("0 0 0.0514", "0 0 0", "0 1 0", "link 14, 51.4 mm")]
            tip = ("0 0 0.0423", "link 15 to the tip centre, 42.3 mm")
        else:
            specs = [(xyz0, rpy0, "0 0 1", what0 + "; abduction about z"),
                     ("0 0 0.0164", "0 0 0", "0 1 0", "j0 -> j1, 16.4 mm"),
                     ("0 0 0.054", "0 0 0", "0 1 0", "proximal link, 54 mm"),
                     ("0 0 0.0384", "0 0 0", "0 1 0", "medial link, 38.4 mm")]
            tip = ("0 0 0.0267", "distal link to the tip centre, 26.7 mm")
        for i in range(4):
            xyz, rpy_s, axis, what = specs[i]
            parent = "palm" if i == 0 else f"{name}_link{i - 1}"
            lo, up = limits[i]
            o.append(f"  <joint name=\"{name}_j{i}\" type=\"revolute\">\n"
                     f"    <!-- Allegro bus joint {bus0 + i} [MAN]; {what} [URDF] -->\n"
                     f"    <parent link=\"{parent}\"/>\n"
                     f"    <child link=\"{name}_link{i}\"/>\n"
                     f"    <origin xyz=\"{xyz}\" rpy=\"{rpy_s}\"/>\n"
                     f"    <axis xyz=\"{axis}\"/>\n"
                     f"    <!-- limits [URDF]; effort {ALG_EFFORT} N m [MAN]; velocity [URDF] -->\n"
                     f"    <limit lower=\"{lo}\" upper=\"{up}\" effort=\"{ALG_EFFORT}\" velocity=\"{ALG_VEL}\"/>\n"
                     "  </joint>\n")
            m = masses[i] * ALG_SCALE
            if thumb and i == 0:
                bsize, bcentre = THUMB12_BOX
                box_src = "box 35.8 x 34 x 45.5 mm, the public link-12 collision box [URDF]"
            else:
                bsize = (W, T, lengths[i])
                bcentre = (0.0, 0.0, lengths[i] / 2)
                box_src = (f"box 19.6 x 27.5 x {lengths[i] * 1e3:g} mm along the link [URDF]")
            ixx, iyy, izz = box_inertia(m, *bsize)
            o.append(f"  <link name=\"{name}_link{i}\">\n")
            o.append(inertial(4, m, bcentre, (ixx, 0, 0, iyy, 0, izz),
                              f"mass {masses[i]} kg [URDF] x {ALG_SCALE:.6f}; CoM and inertia of "
                              f"a uniform {box_src} (estimate)"))
            o.append(f"    <collision name=\"link{i}\">\n"
                     f"      <!-- {box_src} -->\n"
                     f"      <origin xyz=\"{fmt(bcentre[0])} {fmt(bcentre[1])} {fmt(bcentre[2])}\" rpy=\"0 0 0\"/>\n"
                     f"      <geometry><box size=\"{fmt(bsize[0])} {fmt(bsize[1])} {fmt(bsize[2])}\"/></geometry>\n"
                     "    </collision>\n"
                     "  </link>\n")
        mt = ALG_PUBLIC["tip"] * ALG_SCALE
        it = 0.4 * mt * ALG_TIP_R ** 2
        o.append(f"  <joint name=\"{name}_tip_joint\" type=\"fixed\">\n"
                 f"    <!-- fingertip frame: {tip[1]} [URDF] -->\n"
                 f"    <parent link=\"{name}_link3\"/>\n"
                 f"    <child link=\"{name}_tip\"/>\n"
                 f"    <origin xyz=\"{tip[0]}\" rpy=\"0 0 0\"/>\n"
                 "  </joint>\n"
                 f"  <link name=\"{name}_tip\">\n")
        o.append(inertial(4, mt, (0, 0, 0), (it, 0, 0, it, 0, it),
                          f"tip mass {ALG_PUBLIC['tip']} kg [URDF] x {ALG_SCALE:.6f}; uniform "
                          "sphere r 14 mm (estimate)"))
        o.append("    <collision name=\"fingertip\">\n"
                 "      <!-- contact sphere r 14 mm [MAN] centred at the tip frame [URDF] -->\n"
                 "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
                 f"      <geometry><sphere radius=\"{fmt(ALG_TIP_R)}\"/></geometry>\n"
                 "    </collision>\n"
                 "  </link>\n")
    o.append("</robot>\n")
    return "".join(o)


for fname, text in (("dlr-hit-ii.urdf", dlr()), ("allegro-v4.urdf", allegro())):
    assert ")vsgurdf\"" not in text
    with open(f"{OUT}/{fname}", "w") as f:
        f.write(text)
print("scale", ALG_SCALE, "public sum", ALG_PUBLIC_SUM)
