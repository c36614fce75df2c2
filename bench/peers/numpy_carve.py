"""The NumPy peer of the beam carve: every voxel centre of the workspace (2 mm) projected into every
view with the capture's lens model (only the survivors of the earlier views), kept where the mask is set at its nearest pixel. Prints one
JSON line: the best of `repeats` wall times (ms) and the occupied voxel count."""
import json
import sys
import time

import numpy as np

from capture import load


def carve(K, dist, width, height, views, lo, hi, size):
    n = np.floor((hi - lo) / size + 1e-9).astype(int)
    axes = [lo[a] + (np.arange(n[a]) + 0.5) * size for a in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    P = np.stack([X.ravel(), Y.ravel(), Z.ravel()])
    k1, k2, p1, p2, k3 = dist
    for T, mask in views:
        # Only the voxels every earlier view kept are projected (the top view removes most).
        c = T[:3, :3] @ P + T[:3, 3:4]
        x, y = c[0] / c[2], c[1] / c[2]
        r2 = x * x + y * y
        radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
        xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
        yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
        u = np.rint(K[0, 0] * xd + K[0, 2]).astype(int)
        v = np.rint(K[1, 1] * yd + K[1, 2]).astype(int)
        inside = (c[2] > 1) & (u >= 0) & (v >= 0) & (u < width) & (v < height)
        hit = np.zeros(P.shape[1], dtype=bool)
        hit[inside] = mask[v[inside], u[inside]]
        P = P[:, hit]
    return int(P.shape[1])


def main():
    folder, size = sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    K, dist, w, h, views, lo, hi = load(folder)
    best, occupied = 1e30, 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        occupied = carve(K, dist, w, h, views, lo, hi, size)
        best = min(best, time.perf_counter() - t0)
    print(json.dumps({"peer": "numpy_voxel_centres", "ms": best * 1e3, "occupied_voxels": occupied,
                      "views": len(views), "voxel_mm": size}))


if __name__ == "__main__":
    main()
