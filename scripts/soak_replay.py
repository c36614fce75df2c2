#!/usr/bin/env python3
"""Replays the fuzz targets' corpora through the beamgrasp CLI, each input in a fresh process under
a 1 GiB address-space limit (ulimit -v 1048576) and 10 s, and fails on any exit status the README
does not document for that input (a crash, a signal, exit 4 or a time-out).

    soak_replay.py BEAMGRASP SOURCE_DIR WORKDIR CORPUS_ROOT... [--per-target N]

Each CORPUS_ROOT holds a folder per fuzz target (fuzz/corpus, and build-fuzz/corpus where the
fuzzers grew theirs). What each target's input becomes on the command line:
- capture_json: capture.json of a folder with one 64 x 48 view and one laser frame -> `model`;
- config_readers: the first byte picks the reader, as in the fuzz target: odd, a calibration file
  -> `run --robot serial:/dev/null` (it loads and checks the calibration, then cannot reach the
  arm: exit 5); even, a gripper file -> `plan` on the bundled flat hex nut;
- image_mesh: the first byte picks the path: an image as view 00 of the bundled flat hex nut ->
  `model`; a mesh (.ply, .stl, .obj, .off by the byte) -> `capture --sim --object`;
- rapl: the controller's reply lines, served on a pseudo-terminal to `run --robot serial:PTY`.
"""
import os
import pty
import resource
import select
import shutil
import struct
import subprocess
import sys
import time
import zlib

LIMIT_BYTES = 1 << 30
SECONDS = 10
# The documented exit statuses a replayed input may end in (README, "Exit statuses").
ALLOWED = {"capture_json": {0, 1, 3}, "config_readers": {0, 1, 3, 5}, "image_mesh": {0, 1, 3}, "rapl": {1, 3, 5}}


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_BYTES, LIMIT_BYTES))
    os.setsid()


def png(path, w, h, channels):
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    raw = b"".join(b"\0" + bytes(w * channels) for _ in range(h))
    colour = {1: 0, 3: 2}[channels]
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def run(cmd, stdin=None):
    start = time.monotonic()
    try:
        p = subprocess.run(cmd, stdin=subprocess.DEVNULL if stdin is None else stdin, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, timeout=SECONDS, preexec_fn=limit_memory)
        return p.returncode, p.stderr, time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        return "timeout", e.stderr or b"", time.monotonic() - start


def serve_rapl(cmd, lines):
    """Runs cmd with the controller's end of a pseudo-terminal answering each line with the next of
    `lines` (then silence); returns (status, stderr, seconds)."""
    master, slave = pty.openpty()
    name = os.ttyname(slave)
    start = time.monotonic()
    p = subprocess.Popen([a.replace("PTY", name) for a in cmd], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, preexec_fn=limit_memory)
    os.close(slave)
    pending, replies = b"", list(lines)
    while p.poll() is None and time.monotonic() - start < SECONDS:
        ready, _, _ = select.select([master], [], [], 0.05)
        if not ready:
            continue
        try:
            pending += os.read(master, 4096)
        except OSError:  # EIO while no one holds the terminal's other end (not opened yet, or closed)
            time.sleep(0.05)
            continue
        while b"\n" in pending:
            _, pending = pending.split(b"\n", 1)
            if replies:
                try:
                    os.write(master, replies.pop(0) + b"\n")
                except OSError:
                    pass
    if p.poll() is None:
        p.kill()
        p.wait()
        status = "timeout"
    else:
        status = p.returncode
    err = p.stderr.read()
    os.close(master)
    return status, err, time.monotonic() - start


def main():
    args = sys.argv[1:]
    per_target = 200
    if "--per-target" in args:
        i = args.index("--per-target")
        per_target = int(args[i + 1])
        del args[i:i + 2]
    bg, src, work, roots = os.path.abspath(args[0]), os.path.abspath(args[1]), os.path.abspath(args[2]), args[3:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cal = os.path.join(work, "cal.json")
    if subprocess.run([bg, "calibrate", "--robot", "sim", "--seed", "1", "--out", cal],
                      stdout=subprocess.DEVNULL).returncode != 0:
        sys.exit("soak: calibrate failed")
    small = os.path.join(work, "small")
    os.makedirs(os.path.join(small, "views"))
    os.makedirs(os.path.join(small, "laser"))
    png(os.path.join(small, "views", "00.png"), 64, 48, 1)
    png(os.path.join(small, "laser", "000.png"), 64, 48, 3)
    nut = os.path.join(src, "datasets", "hexnut-flat")
    failures, counts = [], {}
    for target in sorted(ALLOWED):
        inputs = []
        for root in roots:
            d = os.path.join(root, target)
            if os.path.isdir(d):
                inputs += [os.path.join(d, f) for f in sorted(os.listdir(d)) if os.path.isfile(os.path.join(d, f))]
        inputs = inputs[:per_target]
        for n, path in enumerate(inputs):
            data = open(path, "rb").read()
            case = os.path.join(work, "case")
            shutil.rmtree(case, ignore_errors=True)
            os.makedirs(case)
            out = os.path.join(case, "out")
            if target == "capture_json":
                folder = os.path.join(case, "capture")
                shutil.copytree(small, folder)
                open(os.path.join(folder, "capture.json"), "wb").write(data)
                status, err, secs = run([bg, "model", folder, "--out", out])
            elif target == "config_readers":
                if not data:
                    continue
                f = os.path.join(case, "in.json")
                open(f, "wb").write(data[1:])
                if data[0] & 1:
                    status, err, secs = run([bg, "run", "--robot", "serial:/dev/null", "--calibration", f, "--out", out])
                else:
                    status, err, secs = run([bg, "plan", nut, "--gripper", f, "--out", out])
            elif target == "image_mesh":
                if not data:
                    continue
                kind = data[0] & 7
                if kind < 4:
                    folder = os.path.join(case, "capture")
                    shutil.copytree(nut, folder)
                    open(os.path.join(folder, "views", "00.png"), "wb").write(data[1:])
                    status, err, secs = run([bg, "model", folder, "--out", out])
                else:
                    f = os.path.join(case, "in" + [".ply", ".stl", ".obj", ".off"][kind - 4])
                    open(f, "wb").write(data[1:])
                    status, err, secs = run([bg, "capture", "--sim", "--object", f, "--noise", "0", "--out", out])
            else:
                lines = data.split(b"\n")
                status, err, secs = serve_rapl([bg, "run", "--robot", "serial:PTY", "--calibration", cal,
                                                "--object", "hexnut", "--out", out], lines)
            counts.setdefault(target, {}).setdefault(str(status), 0)
            counts[target][str(status)] += 1
            if status not in ALLOWED[target]:
                failures.append(f"{target}/{os.path.basename(path)}: exit {status} after {secs:.1f} s: "
                                f"{err[-300:].decode('utf-8', 'replace')}")
    for target, c in sorted(counts.items()):
        print(f"soak {target}: " + ", ".join(f"exit {k}: {v}" for k, v in sorted(c.items())))
    for f in failures:
        print("FAIL " + f)
    shutil.rmtree(work, ignore_errors=True)
    print(f"soak: {sum(sum(c.values()) for c in counts.values())} inputs, {len(failures)} undocumented endings")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
