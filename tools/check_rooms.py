#!/usr/bin/env python3
"""Checks that each room of engine/ includes only the rooms before it (engine/CMakeLists.txt says
the order). Between libraries the build enforces the layering; inside the engine this does.
Usage: check_rooms.py SOURCE_DIR. Exit 0 when every include keeps the order, 1 naming each that
does not. Python's standard library only."""
import pathlib
import re
import sys

ROOMS = ["core", "silhouette", "carve", "laser", "model", "grasp", "observe", "pipeline", "scene"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"engine/([a-z_]+)/')


def main() -> int:
    engine = pathlib.Path(sys.argv[1]) / "engine"
    bad = []
    folders = sorted(p.name for p in engine.iterdir() if p.is_dir())
    for name in folders:
        if name not in ROOMS:
            bad.append(f"engine/{name}/: not a room of the order {ROOMS} (add it to tools/check_rooms.py)")
    for source in sorted(engine.rglob("*.[ch]pp")):
        room = source.parent.name
        if room not in ROOMS:
            continue
        for number, line in enumerate(source.read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if m and m.group(1) in ROOMS and ROOMS.index(m.group(1)) > ROOMS.index(room):
                bad.append(f"{source.relative_to(engine.parent)}:{number}: {room}/ includes the later room {m.group(1)}/")
    for b in bad:
        print(b)
    print(f"{len(bad)} include(s) out of order" if bad else "every room includes only earlier rooms")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
