#!/usr/bin/env python3
"""Writes match_like.json (run from this folder): a match as the camera robot sees it.
It drives an ellipse over the field at about 3 m/s for 10 s (wheel odometry and a heading
sensor as in kidnaps.json) among nine other robots moving on smooth paths, a ball, and
eight people standing beyond the touch lines. The renderer has no motion blur: a frame is
one instant; the sensor's Gaussian blur is raised to 1 px instead."""
import json
import math
import random
import re

FPS, FRAMES = 30.0, 300
random.seed(13)

kidnaps = json.load(open("kidnaps.json"))
scene = {k: kidnaps[k] for k in ("field", "mirror", "seed", "goal_asset", "clutter")}
# An ellipse 14 x 8 m about the center at about 3 m/s (one lap in 11.7 s), facing its way.
OMEGA = 2 * math.pi / 11.7
camera = []
for f in range(FRAMES):
    t = f / FPS
    x, y = 7 * math.cos(OMEGA * t - math.pi / 2), 4 * math.sin(OMEGA * t - math.pi / 2)
    dx, dy = -7 * math.sin(OMEGA * t - math.pi / 2), 4 * math.cos(OMEGA * t - math.pi / 2)
    camera.append([round(x, 4), round(y, 4), round(math.degrees(math.atan2(dy, dx)), 3)])
scene["camera_robot"] = {"body_asset": kidnaps["camera_robot"]["body_asset"], "poses": camera}
scene["odometry"] = kidnaps["odometry"]
scene["heading_sensor"] = kidnaps["heading_sensor"]
robot_asset = kidnaps["robots"][0]["asset"]
robots = []
for i in range(9):
    # A Lissajous path: each robot sweeps its part of the field and turns with its motion.
    cx, cy = random.uniform(-7, 7), random.uniform(-4, 4)
    ax, ay = random.uniform(1.5, 3.5), random.uniform(1.0, 2.5)
    wx, wy = random.uniform(0.3, 0.8), random.uniform(0.3, 0.8)
    px, py = random.uniform(0, 2 * math.pi), random.uniform(0, 2 * math.pi)
    poses = []
    for f in range(FRAMES):
        t = f / FPS
        x, y = cx + ax * math.sin(wx * t + px), cy + ay * math.sin(wy * t + py)
        dx, dy = ax * wx * math.cos(wx * t + px), ay * wy * math.cos(wy * t + py)
        poses.append([round(x, 4), round(y, 4), round(math.degrees(math.atan2(dy, dx)), 2)])
    robots.append({"asset": robot_asset, "poses": poses})
scene["robots"] = robots
scene["ball"] = {"position_m": [1.5, 2.0]}
people = [{"center_m": [x, s * 7.9], "size_m": [0.45, 0.35, 1.75], "color": [0.25, 0.25, 0.5]}
          for x, s in ((-9, 1), (-4, 1), (2, 1), (7, 1), (-7, -1), (-1, -1), (4, -1), (9, -1))]
scene["clutter"] = scene["clutter"] + people
scene["sensor"] = {"blur_sigma_px": 1.0}
text = json.dumps(scene, indent=1)
text = re.sub(r"\[\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+)\s*\]", r"[\1, \2, \3]", text)
with open("match_like.json", "w") as out:
    out.write(text + "\n")
