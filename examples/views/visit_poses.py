#!/usr/bin/env python3
"""Visit the poses `beamgrasp views` planned with your arm, and save what the camera sees.

    beamgrasp views --calibration cal.json --out overview.json
    python3 visit_poses.py overview.json --out capture        # writes capture/overview.png
    beamgrasp views --calibration cal.json --overview capture/overview.png --out views.json
    python3 visit_poses.py views.json --out capture           # writes capture/capture.json and its images
    beamgrasp plan capture --out result                       # result/grasp.json: where to grasp
    beamgrasp views --calibration cal.json --capture capture --out extra.json   # optional: look again
    python3 visit_poses.py extra.json --out capture           # adds the next-best views to capture/

Only the class Arm talks to hardware. As shipped it stands in for one with beamgrasp's simulated
workcell (the object and seed on the command line); replace its four methods with your arm's,
camera's and laser's SDK calls. Everything else is the capture format (capture-format.md).
"""
import argparse
import json
import os
import sys

import numpy as np


class Arm:
    """Your arm, camera and laser. Poses are 4x4 NumPy arrays, mm: robot_from_tool, with the tool
    centre point your controller is set to (the calibration's flange_from_tool)."""

    def __init__(self, args, calibration):
        try:
            import beamgrasp
        except ImportError:  # a source tree: the module is built into build/python
            sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "python"))
            import beamgrasp
        self.beamgrasp = beamgrasp
        self.cell = beamgrasp.sim.Workcell(object=args.object, pose=args.pose, seed=args.seed, physics=False)
        self.cell.set_tool(np.array(calibration["flange_from_tool"], float).reshape(4, 4))

    def move(self, robot_from_tool, straight=False, speed_mm_s=0.0):
        self.cell.move_to(robot_from_tool=robot_from_tool, motion="straight" if straight else "joint",
                          speed_mm_s=speed_mm_s)

    def laser(self, on):
        self.cell.laser(on)

    def grab(self, path):
        """Takes a frame and writes it as a PNG (8-bit gray with the laser off, BGR with it on)."""
        self.beamgrasp.write_png(path, self.cell.grab()["image"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("plan", help="overview.json or views.json from beamgrasp views")
    ap.add_argument("--out", required=True, help="the capture folder")
    ap.add_argument("--object", default="hexnut", help="the simulated stand-in's object")
    ap.add_argument("--pose", default="flat", help="the simulated stand-in's object pose")
    ap.add_argument("--seed", type=int, default=1, help="the simulated stand-in's seed")
    args = ap.parse_args()
    plan = json.load(open(args.plan))
    calibration = json.load(open(plan["calibration"]))  # an absolute path
    arm = Arm(args, calibration)
    capture = plan.get("capture")
    if plan["step"] == "extra":  # more views for a capture already taken: added to its capture.json
        capture = json.load(open(os.path.join(args.out, "capture.json")))
        capture.setdefault("laser", {"frames": []}).setdefault("frames", [])
    for sub in ("views", "laser"):
        os.makedirs(os.path.join(args.out, sub), exist_ok=True)
    laser_on = False
    for pose in plan["poses"]:
        arm.move(np.array(pose["robot_from_tool"], float).reshape(4, 4), pose["motion"] == "straight",
                 pose.get("speed_mm_s", 0.0))
        if pose["laser"] != laser_on:
            arm.laser(pose["laser"])
            laser_on = pose["laser"]
        if "image" not in pose:
            continue
        arm.grab(os.path.join(args.out, pose["image"]))
        # The planned camera pose; a real rig does better with the arm's measured pose (times the
        # calibration's flange_from_camera), which also holds when the arm did not reach exactly.
        shot = {"image": pose["image"], "camera_from_world": pose["camera_from_world"]}
        if capture is None:
            continue
        if pose["role"] in ("view", "extra view"):
            capture["views"].append(shot)
        elif pose["role"] in ("laser frame", "laser end"):
            capture["laser"]["frames"].append(shot)
    if laser_on:
        arm.laser(False)
    if capture is not None:
        tmp = os.path.join(args.out, "capture.json.tmp")
        with open(tmp, "w") as f:
            json.dump(capture, f, indent=1)
        os.replace(tmp, os.path.join(args.out, "capture.json"))
        print(f"wrote {args.out}/capture.json: {len(capture['views'])} views, {len(capture['laser']['frames'])} laser frames")
    else:
        print(f"wrote {args.out}/overview.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
