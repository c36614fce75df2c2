#!/usr/bin/env python3
"""Runs one hostile probe of the beamgrasp CLI and checks everything the hardening rules ask of it.

    probe.py NAME --rc N [--match REGEX] [--mb MB] [--secs S] [--watch DIR] [--out PATH] [--ignore-sigxfsz] -- CMD...

- the exit status is N;
- for a refusal (N != 0), the last line of stderr is "error: ..." and matches REGEX, and no other
  line says "error"; stderr holds no control character but the line ends (escaped text only);
- the command ran in under S seconds (default 10) and its peak resident memory, as the kernel
  counts it for the largest child (RUSAGE_CHILDREN), was under MB (default 300);
- the folder DIR (default: none) is unchanged afterwards, file for file (type, size, mode, mtime,
  a link's target; a folder by its place and mode), except under PATH (the command's --out) when the command succeeded.
Prints one line; exits 1 with the reason on the first failed check.
"""
import argparse
import os
import re
import resource
import signal
import subprocess
import sys
import time


def snapshot(root, skip):
    state = {}
    if not root or not os.path.isdir(root):
        return state
    for base, dirs, files in os.walk(root, followlinks=False):
        for name in dirs + files:
            p = os.path.join(base, name)
            if skip and (p == skip or p.startswith(skip + os.sep)):
                continue
            st = os.lstat(p)
            link = os.readlink(p) if os.path.islink(p) else None
            # A folder counts by its place and mode (its mtime moves when a temporary comes and goes).
            is_dir = os.path.isdir(p) and not link
            state[os.path.relpath(p, root)] = (st.st_mode, 0 if is_dir else st.st_size,
                                               0 if is_dir else st.st_mtime_ns, link)
    return state


def main():
    argv = sys.argv[1:]
    if "--" not in argv:
        sys.exit("usage: probe.py NAME --rc N [...] -- CMD...")
    cut = argv.index("--")
    ap = argparse.ArgumentParser()
    ap.add_argument("name")
    ap.add_argument("--rc", type=int, required=True)
    ap.add_argument("--match", default="")
    ap.add_argument("--mb", type=float, default=300)
    ap.add_argument("--secs", type=float, default=10)
    ap.add_argument("--watch", default="")
    ap.add_argument("--out", default="")
    # A file-size limit's signal ignored, so that a write past it fails with EFBIG (subprocess
    # would restore the default action, which kills).
    ap.add_argument("--ignore-sigxfsz", action="store_true")
    a = ap.parse_args(argv[:cut])
    cmd = argv[cut + 1:]
    watch = os.path.abspath(a.watch) if a.watch else ""
    out = os.path.abspath(a.out) if a.out else ""
    before = snapshot(watch, None)

    def fail(why, err=b""):
        text = err[-600:].decode("utf-8", "replace")
        print(f"FAIL {a.name}: {why}\n  command: {' '.join(cmd)[:300]}\n  stderr: {text}")
        sys.exit(1)

    start = time.monotonic()
    try:
        preexec = (lambda: signal.signal(signal.SIGXFSZ, signal.SIG_IGN)) if a.ignore_sigxfsz else None
        done = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              timeout=a.secs + 20, preexec_fn=preexec)
    except subprocess.TimeoutExpired as e:
        fail(f"still running after {a.secs + 20:.0f} s", e.stderr or b"")
    secs = time.monotonic() - start
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    err = done.stderr
    if done.returncode != a.rc:
        fail(f"exit {done.returncode}, expected {a.rc}", err)
    if a.rc != 0:
        lines = [l for l in err.decode("utf-8", "replace").splitlines() if l.strip()]
        if not lines or not lines[-1].startswith("error: "):
            fail("the last line of stderr is not an 'error: ' message", err)
        if a.match and not re.search(a.match, lines[-1]):
            fail(f"the message does not match '{a.match}'", err)
        if sum("error" in l for l in lines) != 1:
            fail("more than one line says 'error'", err)
    if any(c < 0x20 and c not in (0x0a, 0x0d) for c in err):
        fail("stderr holds raw control characters", err)
    if secs > a.secs:
        fail(f"took {secs:.1f} s, over {a.secs:.0f} s", err)
    if peak_mb > a.mb:
        fail(f"peak memory {peak_mb:.0f} MB, over {a.mb:.0f} MB", err)
    after = snapshot(watch, out if done.returncode == 0 else None)
    if done.returncode == 0 and out:
        before = {k: v for k, v in before.items()
                  if not (os.path.join(watch, k) == out or os.path.join(watch, k).startswith(out + os.sep))}
    if before != after:
        changed = sorted(set(before.items()) ^ set(after.items()))[:6]
        fail(f"the folder {watch} changed: {changed}", err)
    print(f"ok {a.name}: exit {done.returncode}, {secs:.1f} s, {peak_mb:.0f} MB")


if __name__ == "__main__":
    main()
