#!/usr/bin/env python3
"""The rooms of src/isph/ and the layers of the suite point one way
(ctest unit.layers; src/isph/README.md).

    check_layers.py --root SOURCE_DIR
    check_layers.py --self-test

Every C++ file of src/, tests/, verification/, reproduce/ and paper/ sits in
a room of the table below, and its `#include "..."` lines may name a file of
its own room or of a room of a lower layer, never of its layer or above:

    0  src/isph/sph          the SPH core: §2, §3.1-§3.4
    1  src/isph/boundaries   walls and the free surface: §3.5
    1  src/isph/diagnostics  what a run measures, §4.3 and §6, and how it fails
    2  src/isph/pressure     the pressure equation and its solvers: §4-§5
    3  src/isph/projections  one step: §3.6, §4.1-§4.2, Fig. 1, the extensions
    4  src/isph/simulation   the time loop
    5  src/io                output files
    6  src/scene             scene files -> runs
    7  src/cli               the command line
    8  tests, verification, reproduce, paper

An include is looked up beside the including file, then in src/, then in the
top folder of the including file (tests/ for tests/fuzz/); one that names
src/isph/, src/scene/, src/io/ or src/cli/ and no file is reported too (a
path that a move left stale). Also reported: a C++ file loose in src/isph/
or in a folder of src/isph/ that the table does not know, and a file of a
room of src/isph/ that the room's README.md does not name (the rooms are the
book's table of contents).

Exit 0 if all holds, 1 naming every offending file and line.
"""
from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
from pathlib import Path

# (room, layer, what): a room is a folder, relative to the source tree.
ROOMS = [
    ("src/isph/sph", 0, "the SPH core"),
    ("src/isph/boundaries", 1, "walls and the free surface"),
    ("src/isph/diagnostics", 1, "what a run measures and how it fails"),
    ("src/isph/pressure", 2, "the pressure equation and its solvers"),
    ("src/isph/projections", 3, "one step: the projections"),
    ("src/isph/simulation", 4, "the time loop"),
    ("src/io", 5, "output files"),
    ("src/scene", 6, "scenes"),
    ("src/cli", 7, "the command line"),
    ("tests", 8, "the tests"),
    ("verification", 8, "verification"),
    ("reproduce", 8, "the reproduction"),
    ("paper", 8, "the chapters' programs"),
]
LIBRARY = "src/isph"
SOURCES = (".hpp", ".cpp", ".h")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def room_of(rel: str) -> tuple[str, int, str] | None:
    """The room holding `rel` (a path relative to the tree): the longest match."""
    best = None
    for room in ROOMS:
        if rel == room[0] or rel.startswith(room[0] + "/"):
            if best is None or len(room[0]) > len(best[0]):
                best = room
    return best


def sources(root: Path) -> list[str]:
    out = []
    for top in sorted({r[0].split("/")[0] for r in ROOMS}):
        for dirpath, dirnames, filenames in os.walk(root / top):
            dirnames[:] = sorted(d for d in dirnames if not d.startswith("."))
            for name in sorted(filenames):
                if name.endswith(SOURCES):
                    out.append(os.path.relpath(os.path.join(dirpath, name), root))
    return out


def resolve(root: Path, includer: str, target: str) -> str | None:
    top = includer.split("/")[0]
    for base in (os.path.dirname(includer), "src", top):
        cand = os.path.normpath(os.path.join(base, target))
        if (root / cand).is_file():
            return cand
    return None


def check(root: Path) -> tuple[list[str], int, int]:
    """(problems, files, includes between rooms)."""
    problems: list[str] = []
    files = sources(root)
    crossing = 0
    known = {r[0] for r in ROOMS}
    for rel in files:
        if os.path.dirname(rel) == LIBRARY:
            problems.append(f"{rel}: loose in {LIBRARY}/: put it in a room (src/isph/README.md)")
            continue
        room = room_of(rel)
        if rel.startswith(LIBRARY + "/") and (room is None or room[0] == LIBRARY):
            folder = "/".join(rel.split("/")[:3])
            problems.append(f"{rel}: {folder}/ is not a room of tests/check_layers.py")
            continue
        if room is None:
            continue
        text = (root / rel).read_text(encoding="utf-8", errors="replace").split("\n")
        for number, line in enumerate(text, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1)
            found = resolve(root, rel, target)
            if found is None:
                if target.split("/")[0] in ("isph", "scene", "io", "cli"):
                    problems.append(f"{rel}:{number}: includes \"{target}\", which names no file in src/")
                continue
            other = room_of(found)
            if other is None or other[0] == room[0]:
                continue
            crossing += 1
            if other[1] >= room[1]:
                problems.append(
                    f"{rel}:{number}: includes \"{target}\": {room[0]}/ ({room[2]}, layer {room[1]}) "
                    f"may include only rooms of a lower layer; {other[0]}/ ({other[2]}) is layer {other[1]}")
    # The rooms of the library are the book's table of contents: each names its files.
    for room, _, _ in ROOMS:
        if not room.startswith(LIBRARY + "/") or not (root / room).is_dir():
            continue
        readme = root / room / "README.md"
        text = readme.read_text(encoding="utf-8") if readme.is_file() else None
        for name in sorted(os.listdir(root / room)):
            if not name.endswith(SOURCES):
                continue
            if text is None:
                problems.append(f"{room}/: no README.md naming its files and the paper's section")
                break
            if not re.search(r"(?<![\w.])" + re.escape(name) + r"(?![\w])", text) and \
                    not re.search(r"(?<![\w.])" + re.escape(os.path.splitext(name)[0]) + r"\.\{", text):
                problems.append(f"{room}/{name}: not named in {room}/README.md")
    for folder in sorted(p for p in (root / LIBRARY).iterdir() if p.is_dir()) if (root / LIBRARY).is_dir() else []:
        rel = os.path.relpath(folder, root)
        if rel not in known and not any(f.startswith(rel + "/") for f in files):
            problems.append(f"{rel}/: a folder of {LIBRARY}/ that is not a room of tests/check_layers.py")
    return problems, len(files), crossing


def self_test() -> int:
    """The checker must report each planted fault, and nothing else."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)

        def put(rel: str, text: str) -> None:
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / rel).write_text(text, encoding="utf-8")

        put("src/isph/sph/README.md", "kernel.hpp, ops.{hpp,cpp}")
        put("src/isph/sph/kernel.hpp", '#include "isph/pressure/solver.hpp"\n')   # upward
        put("src/isph/sph/ops.hpp", '#include "isph/sph/kernel.hpp"\n')          # fine
        put("src/isph/sph/ops.cpp", '#include "isph/sph/ops.hpp"\n')             # fine
        put("src/isph/pressure/README.md", "solver.hpp")
        put("src/isph/pressure/solver.hpp", '#include "isph/sph/ops.hpp"\n')     # fine
        put("src/isph/pressure/unnamed.hpp", "\n")                               # not in README
        put("src/isph/boundaries/README.md", "walls.hpp")
        put("src/isph/boundaries/walls.hpp", '#include "isph/diagnostics/probe.hpp"\n')  # same layer
        put("src/isph/diagnostics/README.md", "probe.hpp")
        put("src/isph/diagnostics/probe.hpp", '#include "isph/kernel.hpp"\n')   # stale path
        put("src/isph/loose.hpp", "\n")                                          # loose
        put("src/isph/extras/thing.hpp", "\n")                                   # unknown room
        put("src/scene/scene.cpp", '#include "isph/pressure/solver.hpp"\n#include "local.hpp"\n')  # fine
        put("src/cli/main.cpp", '#include "scene/../../tests/helper.hpp"\n')    # up to tests
        put("tests/helper.hpp", '#include "cli/../scene/scene.cpp"\n')           # fine
        problems, _, _ = check(root)
        expected = ["src/isph/sph/kernel.hpp:1", "src/isph/pressure/unnamed.hpp: not named",
                    "src/isph/boundaries/walls.hpp:1", "src/isph/diagnostics/probe.hpp:1",
                    "src/isph/loose.hpp: loose", "src/isph/extras/thing.hpp:", "src/cli/main.cpp:1"]
        for p in problems:
            print(f"  reported: {p}")
        missed = [e for e in expected if not any(p.startswith(e) for p in problems)]
        unexpected = [p for p in problems if not any(p.startswith(e) for e in expected)]
        if missed or unexpected or len(problems) != len(expected):
            print(f"check_layers.py --self-test: FAILED; not reported: {missed}; reported wrongly: {unexpected}")
            return 1
        print(f"check_layers.py --self-test: all {len(expected)} planted faults reported, nothing else")
        return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", type=Path, help="the source tree")
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if not args.root:
        parser.error("--root is needed")
    problems, files, crossing = check(args.root.resolve())
    for p in problems:
        print(f"FAILED: {p}")
    if problems:
        print(f"{len(problems)} problem(s); the layers are in tests/check_layers.py and src/isph/README.md")
        return 1
    print(f"layers: {files} files, {crossing} includes between rooms, each to a lower layer; "
          "every file of src/isph/ in a room and named in its README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
