#!/usr/bin/env python3
"""The Python module's streaming calls against the same calls in C++, in one run.

    PYTHONPATH=build/python python3 bench/python_stream_bench.py build/bench/beamgrasp_bench [CAPTURE ...]

For each bundled capture: BM_StreamCapture (every view and laser frame added to a ModelStream one
at a time, then finish()) from the C++ benchmark, and the same calls through beamgrasp.ModelStream
with the images as NumPy arrays; the median of --runs each and the overhead in percent (the
target: at most 5%). The C++ benchmark runs first, then Python, alternating --rounds times.
"""
import argparse
import json
import os
import statistics
import subprocess
import time

import beamgrasp

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def cpp_ms(bench, name, runs):
    out = subprocess.run([bench, f"--benchmark_filter=BM_StreamCapture/{name}$", "--benchmark_format=json",
                          f"--benchmark_repetitions={runs}", "--benchmark_report_aggregates_only=true"],
                         check=True, capture_output=True, text=True).stdout
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            return b["real_time"]
    raise RuntimeError("no median in the benchmark's output")


def python_ms(capture, runs):
    views = [(capture.view_image(i), capture.view_pose(i)) for i in range(capture.views)]
    frames = [(capture.laser_image(i), capture.laser_pose(i)) for i in range(capture.laser_frames)]
    lo, hi = capture.workspace
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        s = beamgrasp.ModelStream(capture.camera, lo, hi, views=capture.views, laser_frames=capture.laser_frames,
                                  laser_plane=capture.laser_plane, laser_origin=capture.laser_origin,
                                  outside_image=capture.outside_image)
        for i, (img, pose) in enumerate(views):
            s.add_view(i, img, pose)
        for i, (img, pose) in enumerate(frames):
            s.add_laser_frame(i, img, pose)
        s.finish()
        times.append((time.perf_counter() - t) * 1000)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench")
    ap.add_argument("captures", nargs="*", default=["hexnut-tilted", "bracket-tilted"])
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    for name in args.captures:
        capture = beamgrasp.load_capture(os.path.join(SOURCE, "datasets", name))
        bench_name = name.replace("-", "_")
        c, p = [], []
        for _ in range(args.rounds):
            c.append(cpp_ms(args.bench, bench_name, args.runs))
            p.append(python_ms(capture, args.runs))
        cm, pm = statistics.median(c), statistics.median(p)
        print(f"{name}: C++ {cm:.2f} ms, Python {pm:.2f} ms: overhead {100 * (pm - cm) / cm:+.1f}% "
              f"(medians of {args.rounds} rounds of {args.runs} runs)")


if __name__ == "__main__":
    main()
