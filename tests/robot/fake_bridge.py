#!/usr/bin/env python3
"""A robot bridge that misbehaves on purpose (the standard library only), for the bridge tests.

It answers every request of docs/robot-bridge.md like an arm standing still, except the request
named by --on, where it does what --fault says:
  none      answer normally           die       exit with status 7 instead of answering
  hang      never answer (no heartbeats)  garbage   answer with a line that is not JSON
  refuse    answer an error reply with --code  long      answer with a line of 70,000 bytes
  stale     answer the previous id first, then properly
  future    answer an id that was never sent
  slow      take --seconds, with a heartbeat each 0.3 s (hang-heartbeat: the heartbeats stop after 1 s)
  control   an error reply whose message holds an escape sequence
--no-stop answers stop with stopped: false.
--tcp PORT serves one connection on 127.0.0.1:PORT instead of stdin/stdout.
"""
import argparse
import json
import os
import socket
import sys
import threading
import time

IDENTITY = [1.0, 0, 0, 400, 0, 1, 0, 0, 0, 0, 1, 300, 0, 0, 0, 1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fault", default="none")
    ap.add_argument("--on", default="")
    ap.add_argument("--code", default="unreachable")
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--protocol", type=int, default=1)
    ap.add_argument("--no-stop", action="store_true")
    ap.add_argument("--tcp", type=int)
    args = ap.parse_args()
    if args.tcp:
        server = socket.create_server(("127.0.0.1", args.tcp))
        print("listening", file=sys.stderr, flush=True)
        conn, _ = server.accept()
        reader, writer = conn.makefile("r"), conn.makefile("w")
    else:
        reader, writer = sys.stdin, sys.stdout
    lock = threading.Lock()

    def send(obj_or_text):
        text = obj_or_text if isinstance(obj_or_text, str) else json.dumps(obj_or_text)
        with lock:
            writer.write(text + "\n")
            writer.flush()

    for line in reader:
        req = json.loads(line)
        rid, op = req["id"], req["op"]
        reply = {"id": rid, "ok": True}
        if op == "hello":
            reply.update(protocol=args.protocol, bridge="fake_bridge.py", frame_period_s=0.05)
        elif op == "pose":
            reply.update(robot_from_tool=IDENTITY, time=time.monotonic(), moving=False, width=60.0)
        elif op == "gripper":
            reply.update(width=req.get("width", 0))
        elif op == "stop":
            reply.update(stopped=not args.no_stop)
        elif op == "image":
            reply.update(time=time.monotonic(), path="/nonexistent/frame.png")
        if op != args.on:
            send(reply)
            continue
        f = args.fault
        if f == "die":
            os._exit(7)
        elif f == "hang":
            continue
        elif f == "garbage":
            send("this is not json")
        elif f == "refuse":
            send({"id": rid, "ok": False, "error": {"code": args.code, "message": "joint 3 would pass its limit"}})
        elif f == "long":
            send(json.dumps({"id": rid, "ok": True, "pad": "x" * 70000}))
        elif f == "stale":
            send({"id": rid - 1, "ok": True})
            send(reply)
        elif f == "future":
            send({"id": rid + 5, "ok": True})
        elif f in ("slow", "hang-heartbeat"):
            start = time.monotonic()
            while time.monotonic() - start < args.seconds:
                time.sleep(0.3)
                if f == "slow" or time.monotonic() - start < 1.0:
                    send({"id": rid, "heartbeat": True})
            send(reply)
        elif f == "control":
            send({"id": rid, "ok": False, "error": {"code": "fault", "message": "bad \u001b[31mred\u001b[0m"}})
        else:
            send(reply)
    return 0


if __name__ == "__main__":
    sys.exit(main())
