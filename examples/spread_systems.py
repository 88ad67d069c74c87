#!/usr/bin/env python3
"""Writes examples/spread8.json and examples/turret3.json, the two spread test systems of
docs/method.md ("Test system spread8", "Test system turret3"), from the numbers given there.

Fairleads are in today's config format: the earth frame at the mean pose, which is the body
frame with the vessel's reference point at the origin. Anchors: a line of azimuth theta
(counter-clockwise from +x) from fairlead f is anchored at f + R (cos theta, sin theta) on the
seabed (z = -depth). tests/integration/start.rs checks the written coordinates against this rule.

Run from the repository root: python3 examples/spread_systems.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
SEABED = {"stiffness": 3000000.0, "damping": 30000.0}


def direction(azimuth_deg):
    """Unit vector at an azimuth [deg], from the reference angle in the first quadrant and
    the quadrant's signs, so that mirrored azimuths give exactly mirrored anchors."""
    if azimuth_deg <= 90:
        r, sx, sy = azimuth_deg, 1.0, 1.0
    elif azimuth_deg <= 180:
        r, sx, sy = 180 - azimuth_deg, -1.0, 1.0
    elif azimuth_deg <= 270:
        r, sx, sy = azimuth_deg - 180, -1.0, -1.0
    else:
        r, sx, sy = 360 - azimuth_deg, 1.0, -1.0
    a = math.radians(r)
    return sx * math.cos(a), sy * math.sin(a)


def anchor(fairlead, azimuth_deg, radius, depth):
    ux, uy = direction(azimuth_deg)
    return [fairlead[0] + radius * ux, fairlead[1] + radius * uy, -depth]


def spread8():
    with open(os.path.join(HERE, "slack.json")) as f:
        slack = json.load(f)
    paper_line = slack["line_types"]["paper_line"]
    corners = [
        ("bow_port", [100.0, 25.0, 0.0], (40, 50)),
        ("stern_port", [-100.0, 25.0, 0.0], (130, 140)),
        ("stern_starboard", [-100.0, -25.0, 0.0], (220, 230)),
        ("bow_starboard", [100.0, -25.0, 0.0], (310, 320)),
    ]
    lines = []
    for name, f, azimuths in corners:
        for az in azimuths:
            lines.append({
                "name": f"{name}_{az}",
                "line_type": "paper_line",
                "anchor": anchor(f, az, 1080.0, 400.0),
                "fairlead": f,
                "length": 1200.0,
                "segments": 20,
            })
    return {
        "name": "spread8",
        "description": (
            "docs/method.md, 'Test system spread8': eight lines in four bundles, water depth "
            "400 m. Fairleads at the hull corners at the surface, (+-100, +-25, 0) m, given in "
            "the earth frame at the mean pose (= the body frame, x forward, y to port, with the "
            "reference point at the origin); two lines per corner at azimuths (counter-clockwise "
            "from +x) 40/50 deg (bow port), 130/140 (stern port), 220/230 (stern starboard), "
            "310/320 (bow starboard), each anchored at fairlead + 1080 m (cos, sin) of its "
            "azimuth on the seabed (z = -400 m), unstretched length 1200 m, so every line alone "
            "is the slack system's line (T0/(m g H) = 2.44). Line type, seabed and numerical "
            "choices exactly those of examples/slack.json (see its description): buoyancy "
            "diameter 0.106 m, can = 1.0, cat = 0.0, seabed 3e6 N/m3 and 3e4 N s/m3, internal "
            "damping 1e6 N s; 20 segments per line. Line names: corner_azimuth. Written by "
            "examples/spread_systems.py; the mean force is zero by symmetry."
        ),
        "environment": slack["environment"],
        "seabed": slack["seabed"],
        "line_types": {"paper_line": paper_line},
        "lines": lines,
    }


def turret3():
    turret = [80.0, 0.0, -15.0]
    lines = [
        {
            "name": f"chain_{az}",
            "line_type": "chain_95",
            "anchor": anchor(turret, az, 600.0, 150.0),
            "fairlead": turret,
            "length": 680.0,
            "segments": 80,
        }
        for az in (0, 120, 240)
    ]
    return {
        "name": "turret3",
        "description": (
            "docs/method.md, 'Test system turret3': three chains from a turret, water depth "
            "150 m. One fairlead point for all lines, the turret at (80, 0, -15) m, given in the "
            "earth frame at the mean pose (= the body frame with the reference point at the "
            "origin); lines at azimuths 0, 120 and 240 deg, each anchored on the seabed "
            "(z = -150 m) at horizontal radius 600 m from the turret, unstretched length 680 m, "
            "so a long part of each line rests on the seabed. Studless chain of nominal "
            "diameter 0.095 m with the rule-of-thumb properties of method.md: volume-equivalent "
            "and drag diameter 1.8 x 0.095 = 0.171 m (`diameter` and `buoyancy_diameter`; the "
            "seabed contact area uses it too), 180 kg/m in air, EA = 7.71e8 N, CDn 1.333, "
            "CDt 0.64, Can 1.0, Cat 0.5; seabed as the paper systems (3e6 N/m3, 3e4 N s/m3). "
            "80 segments (8.5 m) per line, as method.md asks: at 20 segments only about five "
            "hang free and the horizontal force is several per cent off the catenary. Chosen "
            "here (method.md leaves it open): internal axial damping 4.6e5 N s, about 14% of "
            "critical for the highest axial mode at 80 segments, the criterion of the paper "
            "systems' 1e6 N s at 20. Not symmetric in x. Written by examples/spread_systems.py."
        ),
        "environment": {"water_depth": 150.0, "water_density": 1025.0, "gravity": 9.81},
        "seabed": dict(SEABED),
        "line_types": {
            "chain_95": {
                "diameter": 0.171,
                "buoyancy_diameter": 0.171,
                "mass_per_length": 180.0,
                "axial_stiffness": 771000000.0,
                "cdn": 1.333,
                "cdt": 0.64,
                "can": 1.0,
                "cat": 0.5,
                "internal_damping": 460000.0,
            }
        },
        "lines": lines,
    }


if __name__ == "__main__":
    for name, system in (("spread8", spread8()), ("turret3", turret3())):
        with open(os.path.join(HERE, f"{name}.json"), "w") as f:
            json.dump(system, f, indent=2)
            f.write("\n")
