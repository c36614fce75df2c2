"""The Open3D peer: VoxelGrid.carve_silhouette, view by view, over a dense 2 mm grid of the
workspace, with the capture's intrinsics and poses (Open3D's camera has no lens distortion) and the
same masks. Prints one JSON line: the best of `repeats` wall times (ms), grid creation included."""
import json
import sys
import time

import numpy as np
import open3d as o3d

from capture import load


def main():
    folder, size = sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    K, dist, w, h, views, lo, hi = load(folder)
    params = []
    for T, mask in views:
        p = o3d.camera.PinholeCameraParameters()
        p.intrinsic = o3d.camera.PinholeCameraIntrinsic(w, h, K[0, 0], K[1, 1], K[0, 2], K[1, 2])
        p.extrinsic = T
        params.append((p, o3d.geometry.Image(mask.astype(np.float32))))
    extent = hi - lo
    best, occupied = 1e30, 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        grid = o3d.geometry.VoxelGrid.create_dense(lo, np.array([1.0, 1.0, 1.0]), size, extent[0], extent[1], extent[2])
        for p, img in params:
            grid.carve_silhouette(img, p, keep_voxels_outside_image=False)
        best = min(best, time.perf_counter() - t0)
        occupied = len(grid.get_voxels())
    print(json.dumps({"peer": "open3d_carve_silhouette", "ms": best * 1e3, "occupied_voxels": occupied,
                      "views": len(views), "voxel_mm": size}))


if __name__ == "__main__":
    main()
