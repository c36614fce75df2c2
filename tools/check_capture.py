#!/usr/bin/env python3
"""An independent reader of shared/spec/capture-format.md (Python standard library only).

Usage: check_capture.py CAPTURE_DIR [...]
Checks every rule the spec states: required keys, matrix lengths, finite numbers, rigid poses,
relative paths inside the folder, PNG files that exist, decode (zlib) and match the camera size,
8-bit gray or BGR, laser frames BGR, a unit plane normal. Exit 0 when all folders pass, 1 otherwise.
"""
import json
import math
import os
import struct
import sys
import zlib


class Bad(Exception):
    pass


def numbers(value, key, n):
    if not isinstance(value, list) or len(value) != n:
        raise Bad(f"{key}: expected {n} numbers")
    for i, x in enumerate(value):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise Bad(f"{key}[{i}]: not a finite number")
    return [float(x) for x in value]


def rigid(value, key):
    m = numbers(value, key, 16)
    r = [[m[4 * i + j] for j in range(3)] for i in range(3)]
    for i in range(3):
        for j in range(3):
            dot = sum(r[k][i] * r[k][j] for k in range(3))
            if abs(dot - (1.0 if i == j else 0.0)) > 1e-6:
                raise Bad(f"{key}: rotation not orthonormal")
    det = (r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
           + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]))
    if abs(det - 1.0) > 1e-6 or any(abs(a - b) > 1e-6 for a, b in zip(m[12:], [0, 0, 0, 1])):
        raise Bad(f"{key}: not a rigid pose")


def png_info(path, key):
    """Returns (width, height, channels) after decoding the whole zlib stream."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise Bad(f"{key}: {path} is not a PNG")
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    if ihdr is None:
        raise Bad(f"{key}: {path} has no IHDR")
    w, h, depth, colour = ihdr[:4]
    channels = {0: 1, 2: 3, 6: 4, 4: 2}.get(colour)
    if depth != 8 or channels not in (1, 3):
        raise Bad(f"{key}: {path} must be 8-bit gray or 8-bit colour")
    raw = zlib.decompress(idat)
    if len(raw) != h * (1 + w * channels):
        raise Bad(f"{key}: {path} does not decode to {w}x{h}")
    return w, h, channels


def inside(folder, rel, key):
    if not isinstance(rel, str) or not rel:
        raise Bad(f"{key}: expected a relative path")
    if os.path.isabs(rel):
        raise Bad(f"{key}: absolute path")
    norm = os.path.normpath(rel)
    if norm == ".." or norm.startswith(".." + os.sep):
        raise Bad(f"{key}: path leaves the capture folder")
    path = os.path.join(folder, norm)
    if not os.path.isfile(path):
        raise Bad(f"{key}: {path} does not exist")
    return path


def camera(c, key):
    for k in ("width", "height", "K"):
        if k not in c:
            raise Bad(f"{key}.{k}: missing")
    numbers(c["K"], key + ".K", 9)
    if "dist" in c:
        numbers(c["dist"], key + ".dist", 5)
    return c["width"], c["height"]


def check(folder):
    with open(os.path.join(folder, "capture.json")) as f:
        j = json.load(f)
    for k in ("format", "camera", "workspace", "views"):
        if k not in j:
            raise Bad(f"{k}: missing")
    if j["format"] != "capture/1":
        raise Bad("format: not capture/1")
    size = camera(j["camera"], "camera")
    lo = numbers(j["workspace"]["min"], "workspace.min", 3)
    hi = numbers(j["workspace"]["max"], "workspace.max", 3)
    if any(b <= a for a, b in zip(lo, hi)):
        raise Bad("workspace: empty box")
    if j.get("outside_image", "carve") not in ("carve", "keep"):
        raise Bad("outside_image: bad value")
    if "robot_from_world" in j:
        rigid(j["robot_from_world"], "robot_from_world")

    def view(v, key, allow_mask, bgr):
        wh = camera(v["camera"], key + ".camera") if "camera" in v else size
        rigid(v["camera_from_world"], key + ".camera_from_world")
        w, h, ch = png_info(inside(folder, v["image"], key + ".image"), key + ".image")
        if (w, h) != tuple(wh):
            raise Bad(f"{key}.image: {w}x{h} disagrees with the camera")
        if bgr and ch != 3:
            raise Bad(f"{key}.image: laser frames must be BGR")
        if allow_mask and "mask" in v:
            mw, mh, _ = png_info(inside(folder, v["mask"], key + ".mask"), key + ".mask")
            if (mw, mh) != tuple(wh):
                raise Bad(f"{key}.mask: size disagrees with the camera")

    if "overview" in j:
        view(j["overview"], "overview", False, False)
    if not j["views"]:
        raise Bad("views: empty")
    for i, v in enumerate(j["views"]):
        view(v, f"views[{i}]", True, False)
    frames = 0
    if "laser" in j:
        plane = numbers(j["laser"]["plane_in_camera"], "laser.plane_in_camera", 4)
        if abs(math.sqrt(sum(x * x for x in plane[:3])) - 1.0) > 1e-6:
            raise Bad("laser.plane_in_camera: normal not unit")
        if "origin_in_camera" in j["laser"]:
            numbers(j["laser"]["origin_in_camera"], "laser.origin_in_camera", 3)
        for i, fr in enumerate(j["laser"].get("frames", [])):
            view(fr, f"laser.frames[{i}]", False, True)
            frames += 1
    if "truth" in j:
        inside(folder, j["truth"]["mesh"], "truth.mesh")
        if "world_from_object" in j["truth"]:
            rigid(j["truth"]["world_from_object"], "truth.world_from_object")
    return len(j["views"]), frames


def main(argv):
    ok = True
    for folder in argv[1:]:
        try:
            views, frames = check(folder)
            print(f"ok {folder}: {views} views, {frames} laser frames")
        except (Bad, KeyError, ValueError, OSError, zlib.error) as e:
            print(f"FAIL {folder}: {e}")
            ok = False
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
