#!/usr/bin/env python3
"""Writes other_path.json (run from this folder): bad_odometry.json's field, robots,
clutter and kind of odometry on another path, as a path a team's robot drives that no
parameter was chosen on. Ten seeded waypoints at least 1 m inside the outer lines, each
with a heading of its own, the first on the robot's own half (the robot is omnidirectional: it moves sideways and backwards
too); the wheels report 0.9 times the true distance (bad_odometry: 1.1), drift -0.5 deg/m
(bad_odometry: +0.5), a slip x1.6 for 30 frames (1 s) and a grip x0.4 for 30."""
import json
import random

random.seed(29)
scene = json.load(open("bad_odometry.json"))
points = []
for _ in range(10):
    points.append([round(random.uniform(-8.0, 8.0), 2), round(random.uniform(-5.0, 5.0), 2),
                   round(random.uniform(-180.0, 180.0), 1)])
points[0][0] = -abs(points[0][0])  # kick-off on the robot's own half (x < 0), as in a match
scene["camera_robot"]["waypoints"]["points"] = points
scene["odometry"]["scale_error"] = -0.1
scene["odometry"]["drift_deg_per_m"] = -0.5
scene["odometry"]["slips"] = [{"frame": 150, "frames": 30, "scale": 1.6},
                              {"frame": 400, "frames": 30, "scale": 0.4}]
with open("other_path.json", "w") as out:
    json.dump(scene, out, indent=2)
    out.write("\n")
