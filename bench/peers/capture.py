"""Reads what the carving peers need from a capture folder (../../shared/spec/capture-format.md):
the camera, each view's pose and its mask, and the workspace. Masks come from truth/masks/ (the
exact coverage masks the simulator writes) unless the view names its own. Only the standard library
and NumPy: PNGs are decoded here (8-bit grey or RGB, non-interlaced), outside any timing."""
import json
import os
import struct
import zlib

import numpy as np


def read_png_grey(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace != 0 or colour not in (0, 2):
                raise ValueError(f"{path}: only 8-bit grey or RGB, non-interlaced PNGs are read here")
            channels = 1 if colour == 0 else 3
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8)
    stride = width * channels
    rows = raw.reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        kind, line = rows[y, 0], rows[y, 1:].astype(np.int32)
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 255
        else:  # Sub, Average, Paeth depend on the left neighbour: byte by byte
            cur = np.zeros(stride, dtype=np.int32)
            for x in range(stride):
                a = cur[x - channels] if x >= channels else 0
                b = prev[x]
                c = prev[x - channels] if x >= channels else 0
                if kind == 1:
                    p = a
                elif kind == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (line[x] + p) & 255
        out[y] = cur
        prev = cur
    img = out.reshape(height, width, channels)
    return img[:, :, 0].astype(np.uint8)


def load(folder):
    with open(os.path.join(folder, "capture.json")) as f:
        c = json.load(f)
    cam = c["camera"]
    K = np.array(cam["K"], dtype=float).reshape(3, 3)
    dist = np.array(cam.get("dist", [0, 0, 0, 0, 0]), dtype=float)
    views = []
    for i, v in enumerate(c["views"]):
        T = np.array(v["camera_from_world"], dtype=float).reshape(4, 4)
        mask_file = v.get("mask", os.path.join("truth", "masks", f"{i:02d}.png"))
        mask = read_png_grey(os.path.join(folder, mask_file)) > 127
        views.append((T, mask))
    ws = c["workspace"]
    return K, dist, int(cam["width"]), int(cam["height"]), views, np.array(ws["min"]), np.array(ws["max"])
