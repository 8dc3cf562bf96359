#!/usr/bin/env python3
"""The layer rule of docs/architecture.md, checked.

Reads every #include of src/, include/jettison/, cli/, fuzz/ and bench/ and fails on one that
breaks the rule: a folder may use only the folders below it (LAYERS), through their public
headers, and private headers ("folder/x_impl.h") only of its own folder (core's util.h and
h5_util.h are for every folder of src/). With --objects BUILD_DIR it also reads the symbols of
the library's object files (nm) and fails on a call that breaks the rule or on files that call
each other in a circle.

Exit status: 0 the rule holds, 1 it is broken (each breach printed as FILE:LINE: what), 2 bad
usage or a header with no owner (add it to OWNER below).
"""
import argparse
import collections
import os
import re
import subprocess
import sys

# Which folders each folder may use, lowest first. A folder not named here has no sources.
LAYERS = {
    "core": [],
    "atmosphere": ["core"],
    "mesh": ["core"],
    "dynamics": ["core", "atmosphere"],
    "polar": ["core"],
    "cfd": ["core"],
    "estimate": ["core", "mesh", "polar"],
    "helicopter": ["core", "atmosphere", "dynamics"],
    "trajectory": ["core", "atmosphere", "mesh", "dynamics", "polar", "estimate", "helicopter"],
    "clearance": ["core", "mesh", "dynamics", "trajectory"],
    "envelope": ["core", "atmosphere", "mesh", "dynamics", "polar", "helicopter",
                 "trajectory", "clearance"],
    "output": ["core", "atmosphere", "mesh", "dynamics", "polar", "helicopter", "trajectory",
               "clearance", "envelope"],
    "example": ["core", "mesh", "polar", "estimate"],
}
LIBRARY = sorted(LAYERS)

# The folder that owns each public header.
OWNER = {
    "core.h": "core", "config.h": "core", "units.h": "core",
    "atmosphere.h": "atmosphere",
    "mesh.h": "mesh",
    "dynamics.h": "dynamics",
    "polar.h": "polar", "samples.h": "polar", "polar_job.h": "polar",
    "cfd.h": "cfd",
    "estimate.h": "estimate", "panel.h": "estimate",
    "helicopter.h": "helicopter",
    "trajectory.h": "trajectory", "drop.h": "trajectory", "store.h": "trajectory",
    "airflow.h": "trajectory",
    "clearance.h": "clearance",
    "envelope.h": "envelope", "run.h": "envelope", "run_data.h": "envelope",
    "uncertainty.h": "envelope",
    "output.h": "output", "plots.h": "output", "gltf.h": "output", "render.h": "output",
    "report.h": "output",
    "example.h": "example",
    "jettison.h": None,  # the umbrella: for programs over the library, never inside it
}
# Private headers of core that every folder of src/ may use.
SHARED_PRIVATE = {"core/util.h", "core/h5_util.h"}
# Private headers one other folder may use, and why (docs/architecture.md).
FRIENDS = {
    # the clearance queries walk the mesh's tree in place; a public tree API has no other user
    ("clearance", "mesh/mesh_internal.h"),
    ("clearance", "mesh/bvh.h"),
    # the export writes the drop file's datasets again per state, from the one column table
    ("envelope", "trajectory/traj_columns.h"),
}
GENERATED = {"jt_version.h"}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


class Breaches:
    def __init__(self):
        self.lines = []

    def add(self, where, what):
        self.lines.append(f"{where}: {what}")


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                yield number, m.group(1)


def header_owner(name, where):
    if name not in OWNER:
        print(f"{where}: include/jettison/{name} has no owner: add it to OWNER in "
              f"tools/check_layers.py", file=sys.stderr)
        sys.exit(2)
    return OWNER[name]


def may_use(user, used):
    return used == user or used in LAYERS.get(user, [])


def check_library_file(root, rel, folder, out):
    """A file of src/FOLDER or a public header owned by FOLDER."""
    for number, inc in includes(os.path.join(root, rel)):
        where = f"{rel}:{number}"
        if inc.startswith("jettison/"):
            owner = header_owner(inc[len("jettison/"):], where)
            if owner is None:
                out.add(where, f'"{inc}" is the umbrella header: include what you use')
            elif not may_use(folder, owner):
                out.add(where, f'{folder}/ may not use {owner}/ ("{inc}"): '
                        f"{folder} may use {', '.join(LAYERS[folder]) or 'nothing'}")
        elif "/" in inc:
            other = inc.split("/")[0]
            if not rel.startswith("include/") and (inc in SHARED_PRIVATE or
                                                   (folder, inc) in FRIENDS):
                continue
            if other != folder:
                out.add(where, f'"{inc}" is private to {other}/: use its public header')
        elif inc not in GENERATED and not os.path.exists(
                os.path.join(root, os.path.dirname(rel), inc)):
            out.add(where, f'"{inc}": name the folder ("{folder}/{inc}")')


def check_program_file(root, rel, out):
    """cli/ uses the public headers only; fuzz/ and bench/ may reach inside the library (to
    drive or time one internal function) but never into the program (cli/)."""
    top = rel.split("/")[0]
    for number, inc in includes(os.path.join(root, rel)):
        where = f"{rel}:{number}"
        first = inc.split("/")[0]
        if inc.startswith("jettison/"):
            header_owner(inc[len("jettison/"):], where)
        elif top == "cli" and (first in LIBRARY or first == "src"):
            out.add(where, f'"{inc}" is inside the library: cli/ uses the public headers only')
        elif top != "cli" and (first == "cli" or "cli/" in inc):
            out.add(where, f'"{inc}" is a file of the program: {top}/ links the library')


def source_files(root, top):
    for dirpath, _, files in os.walk(os.path.join(root, top)):
        for f in sorted(files):
            if f.endswith((".c", ".h", ".cpp")):
                yield os.path.relpath(os.path.join(dirpath, f), root)


def check_includes(root, out):
    for rel in source_files(root, "src"):
        folder = rel.split("/")[1]
        if folder not in LAYERS:
            out.add(rel, f"src/{folder}/ is not in the layer rule (LAYERS)")
            continue
        check_library_file(root, rel, folder, out)
    for rel in source_files(root, "include/jettison"):
        owner = header_owner(os.path.basename(rel), rel)
        if owner is not None:
            check_library_file(root, rel, owner, out)
    for top in ("cli", "fuzz", "bench"):
        for rel in source_files(root, top):
            check_program_file(root, rel, out)


def check_header_lists(root, out):
    """The umbrella header includes every public header, and docs/api.md names each."""
    headers = sorted(f for f in os.listdir(os.path.join(root, "include", "jettison"))
                     if f.endswith(".h") and f != "jettison.h")
    umbrella = {inc for _, inc in includes(os.path.join(root, "include/jettison/jettison.h"))}
    api_path = os.path.join(root, "docs", "api.md")
    api = open(api_path, encoding="utf-8").read() if os.path.exists(api_path) else ""
    for h in headers:
        if "jettison/" + h not in umbrella:
            out.add("include/jettison/jettison.h", f'does not include "jettison/{h}"')
        if not re.search(r"`(jettison/)?" + re.escape(h) + "`", api):
            out.add("docs/api.md", f"does not name the public header `{h}`")


def object_symbols(root, build):
    """{"src/polar/model": (defined, undefined)} for the library's object files (those whose
    source is still there: a build folder keeps the objects of moved files)."""
    objects = {}
    for dirpath, _, files in os.walk(build):
        for f in files:
            path = os.path.join(dirpath, f)
            m = re.search(r"\.dir/(src/[^/]+/[^/]+)\.c\.o$", path)
            if not m or not os.path.exists(os.path.join(root, m.group(1) + ".c")):
                continue
            text = subprocess.run(["nm", "-P", path], capture_output=True, text=True,
                                  check=True).stdout
            defined, undefined = set(), set()
            for line in text.splitlines():
                parts = line.split()
                if len(parts) < 2:
                    continue
                if parts[1] == "U":
                    undefined.add(parts[0])
                elif parts[1] in ("T", "D", "B", "R"):
                    defined.add(parts[0])
            objects[m.group(1)] = (defined, undefined)
    return objects


def strongly_connected(graph):
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def check_calls(root, build, out):
    objects = object_symbols(root, build)
    if not objects:
        print(f"{build}: no object files of src/ found (build the library first)",
              file=sys.stderr)
        sys.exit(2)
    definer = {}
    for name, (defined, _) in objects.items():
        for s in defined:
            definer[s] = name
    graph = {}
    for name, (_, undefined) in objects.items():
        graph[name] = {definer[s] for s in undefined if s in definer and definer[s] != name}
        folder = name.split("/")[1]
        for s in sorted(undefined):
            other = definer.get(s)
            if other and not may_use(folder, other.split("/")[1]):
                out.add(name + ".c", f"calls {s} of {other}.c: {folder}/ may not use "
                        f"{other.split('/')[1]}/")
    for group in strongly_connected(graph):
        out.add(group[0] + ".c", "files call each other in a circle: " +
                ", ".join(g + ".c" for g in group))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--root", default=os.path.join(os.path.dirname(__file__), ".."),
                   help="the repository (default: this script's)")
    p.add_argument("--objects", metavar="BUILD_DIR",
                   help="also check the calls between the library's object files")
    a = p.parse_args()
    out = Breaches()
    check_includes(a.root, out)
    check_header_lists(a.root, out)
    if a.objects:
        check_calls(a.root, a.objects, out)
    for line in out.lines:
        print(line)
    if out.lines:
        print(f"check_layers: {len(out.lines)} breach(es) of the layer rule "
              f"(docs/architecture.md)", file=sys.stderr)
        return 1
    print("check_layers: the layer rule holds" + (" (includes and calls)" if a.objects else
                                                  " (includes)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
