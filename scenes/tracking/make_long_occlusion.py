#!/usr/bin/env python3
"""Writes long_occlusion.json (run from this folder): the camera robot circles the center
5.5 m out at 2 m/s for 12 s while five robots drive with it 3.3 m out, between it and the
center circle, hiding most of the circle; twice they fall back (frames 120-150 and
270-300) and it is seen again. Wheel odometry as in standard_odometry.json."""
import json
import math
import re

FPS, FRAMES = 30.0, 360
CAMERA_R, ESCORT_R, AWAY_R = 5.5, 3.3, 7.5
OMEGA = 2.0 / CAMERA_R  # rad/s along the circle
OFFSETS_DEG = (-15.0, -7.5, 0.0, 7.5, 15.0)
# It starts 1.1 m inside its own half (x < 0), as the tracker's own-half start expects: on
# the center line, where the circle once started, the first pose's x is a coin toss.
START_RAD = -math.pi / 2 - 0.2


def escort_radius(frame):
    # Out to AWAY_R and back during each gap, easing over 10 frames.
    for start, end in ((120, 150), (270, 300)):
        if start - 10 <= frame < start:
            return ESCORT_R + (AWAY_R - ESCORT_R) * (frame - start + 10) / 10
        if start <= frame < end:
            return AWAY_R
        if end <= frame < end + 10:
            return AWAY_R - (AWAY_R - ESCORT_R) * (frame - end) / 10
    return ESCORT_R


def pose(r, a, heading):
    return [round(r * math.cos(a), 4), round(r * math.sin(a), 4), round(math.degrees(heading), 3)]


standard = json.load(open("standard_odometry.json"))
camera, escorts = [], [[] for _ in OFFSETS_DEG]
for f in range(FRAMES):
    a = START_RAD + OMEGA * f / FPS
    camera.append(pose(CAMERA_R, a, a + math.pi / 2))
    for e, off in zip(escorts, OFFSETS_DEG):
        b = a + math.radians(off)
        e.append(pose(escort_radius(f), b, b + math.pi / 2))
scene = dict(standard)
scene["camera_robot"] = {"body_asset": standard["camera_robot"]["body_asset"], "poses": camera}
robot_asset = standard["robots"][0]["asset"]
scene["robots"] = [{"asset": robot_asset, "poses": e} for e in escorts] + standard["robots"][:2]
text = json.dumps(scene, indent=1)
# One pose (or other short list of numbers) per line.
text = re.sub(r"\[\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+)\s*\]", r"[\1, \2, \3]", text)
with open("long_occlusion.json", "w") as out:
    out.write(text + "\n")
