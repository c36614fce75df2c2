#!/usr/bin/env python3
"""The reference robot bridge (docs/robot-bridge.md): serves beamgrasp's simulated workcell.

    beamgrasp run --robot "bridge:python3 examples/bridge/sim_bridge.py --object hexnut --pose tilted --seed 3" \
        --seed 3 --calibration cal.json

gives the same grasp as `beamgrasp run --robot sim --object hexnut --pose tilted --seed 3 --calibration cal.json`.
A bridge for a real arm has the same shape: read one JSON request a line from stdin (or a TCP
connection with --listen), do it with the vendor's SDK, write one JSON reply a line to stdout.
Only the device calls (the `wc.` lines) change.
"""
import argparse
import base64
import json
import os
import socket
import sys
import threading

try:
    import beamgrasp
except ImportError:  # run from a source tree: the module is built into build/python
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "python"))
    import beamgrasp

PROTOCOL = 1


class Link:
    """One JSON object a line, each way; writes from the heartbeat thread and the main loop interleave whole lines."""

    def __init__(self, reader, writer):
        self.reader, self.writer, self.lock = reader, writer, threading.Lock()

    def lines(self):
        for raw in self.reader:
            line = raw.strip()
            if line:
                yield line

    def send(self, obj):
        text = json.dumps(obj, ensure_ascii=True, separators=(",", ":"), allow_nan=False) + "\n"
        with self.lock:
            self.writer.write(text)
            self.writer.flush()


class Heartbeat:
    """While a motion runs: {"id": N, "heartbeat": true} each half second (the spec asks for one a second)."""

    def __init__(self, link, request_id):
        self.link, self.id, self.done = link, request_id, threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)

    def run(self):
        while not self.done.wait(0.5):
            self.link.send({"id": self.id, "heartbeat": True})

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.done.set()
        self.thread.join()


def matrix(rows):
    return [float(x) for row in rows for x in row]


def pose_of(numbers):
    if not isinstance(numbers, list) or len(numbers) != 16:
        raise ValueError("a pose is 16 numbers, row-major")
    return [numbers[0:4], numbers[4:8], numbers[8:12], numbers[12:16]]


def serve(link, wc, args):
    for line in link.lines():
        try:
            req = json.loads(line)
            rid = req["id"]
        except (ValueError, KeyError, TypeError):
            continue  # not a request: nothing to name in a reply
        op = req.get("op")
        try:
            before = wc.motion_seconds
            reply = handle(link, wc, args, rid, op, req)
            if op in ("move_to", "wait", "gripper") and reply.get("ok"):
                reply["seconds"] = wc.motion_seconds - before  # the simulated clock's account
        except beamgrasp.MotionError as e:
            reply = error(rid, "unreachable", str(e))
        except (beamgrasp.InputError, ValueError, KeyError, TypeError) as e:
            reply = error(rid, "bad_request", str(e))
        except Exception as e:  # the device failed: the host stops the cycle and asks for a stop
            reply = error(rid, "fault", f"{type(e).__name__}: {e}")
        link.send(reply)


def error(rid, code, message):
    return {"id": rid, "ok": False, "error": {"code": code, "message": message[:1000]}}


def handle(link, wc, args, rid, op, req):
    ok = {"id": rid, "ok": True}
    if op == "hello":
        if req.get("protocol") != PROTOCOL:
            return error(rid, "bad_request", f"this bridge speaks protocol {PROTOCOL}")
        wc.set_tool(pose_of(req["flange_from_tool"]))
        return {**ok, "protocol": PROTOCOL, "bridge": f"sim_bridge.py (beamgrasp {beamgrasp.__version__})",
                "frame_period_s": wc.frame_period_s, "verdict": not args.board}
    if op == "move_to":
        wait = bool(req.get("wait", True))
        # The flange's pose as sent (an arm commanded at its flange); else the tool's.
        flange = pose_of(req["robot_from_flange"]) if "robot_from_flange" in req else None
        tool = None if flange else pose_of(req["robot_from_tool"])
        with Heartbeat(link, rid):
            wc.move_to(robot_from_tool=tool, robot_from_flange=flange, motion=req.get("motion", "joint"),
                                 speed_mm_s=float(req.get("speed_mm_s", 0)), name=str(req.get("name", "")), wait=wait)
        return ok
    if op == "wait":
        with Heartbeat(link, rid):
            wc.wait()
            return ok
    if op == "pose":
        p = wc.pose(req.get("at"))
        return {**ok, "robot_from_tool": matrix(p["robot_from_tool"]), "robot_from_flange": matrix(p["robot_from_flange"]),
                "time": p["time"], "moving": p["moving"], "width": p["width"]}
    if op == "gripper":
        with Heartbeat(link, rid):
            if req["action"] == "close":
                return {**ok, "width": wc.gripper_close(float(req["width"]))}
            if req["action"] == "open":
                wc.gripper_open(float(req["width"]))
                return {**ok, "width": float(req["width"])}
        return error(rid, "bad_request", "action must be open or close")
    if op == "image":
        frame = wc.grab()
        if args.images:
            path = os.path.join(args.images, f"frame_{rid:06d}.png")
            beamgrasp.write_png(path, frame["image"])
            return {**ok, "time": frame["time"], "path": os.path.abspath(path)}
        png = beamgrasp.encode_png(frame["image"])  # OpenCV's default: quicker than stored or deflated here
        return {**ok, "time": frame["time"], "png_base64": base64.b64encode(png).decode("ascii")}
    if op == "laser":
        wc.laser(bool(req["on"]))
        return ok
    if op == "stop":
        return {**ok, "stopped": bool(wc.stop())}
    if op == "verdict":
        v = wc.verdict()
        return {**ok, "held": v["held"], "pad_rays": v["pad_rays"], "detail": v["detail"], "true_width": v["true_width"]}
    return error(rid, "unsupported", f"no such request: {op!r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--object", default="hexnut", help="hexnut, bracket, a set's object name, or a mesh file (mm)")
    ap.add_argument("--pose", default="flat", choices=["flat", "tilted", "random"])
    ap.add_argument("--seed", type=int, default=1, help="the pose, the sensor noise and the arm's errors")
    ap.add_argument("--pose-error-mm", type=float, default=0.0)
    ap.add_argument("--pose-error-deg", type=float, default=0.0)
    ap.add_argument("--laser-timing-ms", type=float, default=0.0)
    ap.add_argument("--gripper", help="gripper JSON (the host's --gripper)")
    ap.add_argument("--no-physics", action="store_true", help="judge holds by rays from the pads only")
    ap.add_argument("--board", action="store_true", help="the calibration checkerboard on the table (for calibrate)")
    ap.add_argument("--images", help="write frames as PNG files here and reply with their paths (else inline base64)")
    ap.add_argument("--listen", type=int, help="serve one TCP connection on 127.0.0.1:PORT instead of stdin/stdout")
    args = ap.parse_args()
    try:
        wc = beamgrasp.sim.Workcell(object=args.object, pose=args.pose, seed=args.seed,
                                    pose_error_mm=args.pose_error_mm, pose_error_deg=args.pose_error_deg,
                                    laser_timing_ms=args.laser_timing_ms, physics=not args.no_physics,
                                    gripper=args.gripper, board=args.board)
    except beamgrasp.Error as e:
        print(f"sim_bridge.py: {e}", file=sys.stderr)
        return 1
    if args.images:
        os.makedirs(args.images, exist_ok=True)
    if args.listen:
        with socket.create_server(("127.0.0.1", args.listen)) as server:
            print(f"sim_bridge.py: listening on 127.0.0.1:{args.listen}", file=sys.stderr, flush=True)
            conn, _ = server.accept()
            with conn, conn.makefile("r", encoding="ascii", newline="\n") as r, \
                    conn.makefile("w", encoding="ascii", newline="\n") as w:
                serve(Link(r, w), wc, args)
        return 0
    serve(Link(sys.stdin, sys.stdout), wc, args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
