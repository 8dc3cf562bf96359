#!/usr/bin/env python3
"""An independent reader of the GLB files of `jettison view` (tests/output/test_gltf.c).

Oracle: the file is parsed here from the glTF 2.0 specification alone (struct + json + numpy,
none of Jettison's code), and its animation is compared with the trajectory that `jettison
export RUN --format csv --series S --state N` writes from the run database. The axis conversion
is applied here on its own: (X, Y, Z)_gltf = (-y, -z, x) of helicopter (or ground) axes, and
the store's translation is its mesh origin, r_cg - R(q) cg_store.

usage: check_glb.py FILE.glb [EXPORT.csv] --frame helicopter|ground --cg X,Y,Z
         [--content all|helicopter|store]
         [--min-distance D --distance-tol T --t-min T] [--t-contact T]
         [--max-heli N] [--max-store N] [--dump FILE] [--describe]

Checks the container (header, chunk types and lengths, 4-byte alignment of every view and
accessor), each accessor's min/max against its data, the store's (and in the ground frame the
helicopter's) LINEAR tracks at the stored times and poses, the closest-point segment's length
and STEP key, the contact marker's key, the triangle budgets. --content helicopter: the
helicopter's node and parts alone, at the origin, no animation, no store, no markers
(EXPORT.csv not needed); store: no helicopter node, the store's tracks as above, the markers at
the scene's root.
Prints "ok ..." and exits 0, or prints what failed and exits 1. --dump writes the store track
(t x y z qx qy qz qw, glTF axes) for the C test to compare with the library's own pose
function. --describe prints after the "ok" line one tab-separated line per fact the C test
asserts on: the scene's roots and extras, each node (its parent and translation), each mesh
node's first primitive (material, alphaMode, alpha, emissive, SHA-256 of its POSITION data),
each animation channel (SHA-256 of its sampler's input and output data).
"""
import hashlib
import argparse
import csv
import json
import struct
import sys

import numpy as np

F32_EPS = float(np.finfo(np.float32).eps)
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
DTYPES = {5126: "<f4", 5125: "<u4", 5123: "<u2", 5121: "u1"}


class Failed(Exception):
    pass


def need(cond, what):
    if not cond:
        raise Failed(what)


def read_glb(path):
    data = open(path, "rb").read()
    need(len(data) >= 28, "shorter than a GLB header and one chunk")
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    need(magic == b"glTF" and version == 2, f"header {magic!r} version {version}")
    need(length == len(data), f"header length {length}, file {len(data)} bytes")
    jlen, jtype = struct.unpack_from("<II", data, 12)
    need(jtype == 0x4E4F534A and jlen % 4 == 0, f"JSON chunk type {jtype:#x} length {jlen}")
    doc = json.loads(data[20:20 + jlen].decode("utf-8"))
    off = 20 + jlen
    blen, btype = struct.unpack_from("<II", data, off)
    need(btype == 0x004E4942 and blen % 4 == 0, f"BIN chunk type {btype:#x} length {blen}")
    need(off + 8 + blen == length, "chunks do not end at the file's end")
    binary = data[off + 8:off + 8 + blen]
    need(len(doc["buffers"]) == 1 and doc["buffers"][0]["byteLength"] <= blen,
         "one buffer, within the BIN chunk")
    return doc, binary


def accessor(doc, binary, k):
    a = doc["accessors"][k]
    v = doc["bufferViews"][a["bufferView"]]
    start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    need(start % 4 == 0, f"accessor {k} starts at {start}, not 4-byte aligned")
    comps = COMPONENTS[a["type"]]
    dt = np.dtype(DTYPES[a["componentType"]])
    n = a["count"] * comps
    need(start + n * dt.itemsize <= v.get("byteOffset", 0) + v["byteLength"],
         f"accessor {k} runs past its view")
    x = np.frombuffer(binary, dtype=dt, count=n, offset=start).reshape(a["count"], comps)
    if "min" in a:
        need(np.array_equal(np.array(a["min"], dtype=dt), x.min(axis=0)), f"accessor {k} min")
        need(np.array_equal(np.array(a["max"], dtype=dt), x.max(axis=0)), f"accessor {k} max")
    return a, x


def check_container(doc, binary):
    for i, v in enumerate(doc["bufferViews"]):
        need(v.get("byteOffset", 0) % 4 == 0, f"bufferView {i} not 4-byte aligned")
        need(v.get("byteOffset", 0) + v["byteLength"] <= len(binary), f"bufferView {i} past end")
    for k in range(len(doc["accessors"])):
        accessor(doc, binary, k)
    for m in doc["meshes"]:
        for p in m["primitives"]:
            need("min" in doc["accessors"][p["attributes"]["POSITION"]], "POSITION without min")
    for anim in doc.get("animations", []):
        for s in anim["samplers"]:
            need("min" in doc["accessors"][s["input"]], "animation input without min/max")


def node_index(doc, name):
    found = [i for i, n in enumerate(doc["nodes"]) if n.get("name") == name]
    return found[0] if found else None


def channels(doc):
    if "animations" not in doc:
        return {}
    anim = doc["animations"][0]
    out = {}
    for c in anim["channels"]:
        s = anim["samplers"][c["sampler"]]
        out[(c["target"]["node"], c["target"]["path"])] = s
    return out


def to_gltf(v):
    """(X, Y, Z)_gltf = (-y, -z, x), rows of vectors"""
    return np.stack([-v[:, 1], -v[:, 2], v[:, 0]], axis=1)


def quat_rotate(q, v):
    """q (w, x, y, z) rows rotating v rows"""
    w, u = q[:, :1], q[:, 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(head)
            if name not in ("series",)}
    return cols


def columns(cols, names):
    return np.stack([cols[n] for n in names], axis=1)


def expect_track(doc, binary, chan, node, t_csv, pos, quat, what):
    need((node, "translation") in chan and (node, "rotation") in chan, f"{what}: no track")
    for path in ("translation", "rotation"):
        s = chan[(node, path)]
        need(s.get("interpolation", "LINEAR") == "LINEAR", f"{what} {path}: not LINEAR")
        _, t = accessor(doc, binary, s["input"])
        need(np.array_equal(t[:, 0], t_csv.astype(np.float32)),
             f"{what} {path}: keyframe times are not the stored sample times")
    _, tr = accessor(doc, binary, chan[(node, "translation")]["output"])
    _, rq = accessor(doc, binary, chan[(node, "rotation")]["output"])
    want_t = to_gltf(pos)
    tol = 1e-6 + 4 * F32_EPS * np.abs(want_t)
    bad = np.abs(tr - want_t) > tol
    need(not bad.any(), f"{what} translation differs at {np.argwhere(bad)[:3].tolist()}: "
                        f"{tr[bad][:3]} vs {want_t[bad][:3]}")
    qn = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    want_q = np.stack([-qn[:, 2], -qn[:, 3], qn[:, 1], qn[:, 0]], axis=1)  # x y z w
    d = np.minimum(np.abs(rq - want_q).max(axis=1), np.abs(rq + want_q).max(axis=1))
    need((d < 1e-6).all(), f"{what} rotation differs by {d.max()} at sample {d.argmax()}")
    need(np.allclose(np.linalg.norm(rq, axis=1), 1.0, atol=1e-6), f"{what}: non-unit quaternion")
    n = doc["nodes"][node]
    need(np.array_equal(np.array(n["translation"], np.float32), tr[0]) and
         np.array_equal(np.array(n["rotation"], np.float32), rq[0]),
         f"{what}: the node's own pose is not the first keyframe")
    return tr, rq


def triangles_under(doc, binary, node):
    total = 0
    for c in doc["nodes"][node].get("children", []):
        child = doc["nodes"][c]
        if "mesh" not in child or child.get("name") in ("closest-points", "contact"):
            continue
        for p in doc["meshes"][child["mesh"]]["primitives"]:
            need(p.get("mode", 4) == 4, "a part primitive that is not TRIANGLES")
            total += doc["accessors"][p["indices"]]["count"] // 3
    return total


def step_key(doc, binary, chan, node, t_expect, t0, what):
    s = chan.get((node, "scale"))
    need(s is not None and s["interpolation"] == "STEP", f"{what}: no STEP scale track")
    _, keys = accessor(doc, binary, s["input"])
    _, scale = accessor(doc, binary, s["output"])
    need(np.array_equal(scale[-1], [1, 1, 1]), f"{what}: not shown at the end")
    if np.float32(t_expect) > np.float32(t0):
        need(len(keys) == 2 and keys[1, 0] == np.float32(t_expect) and
             np.array_equal(scale[0], [0, 0, 0]), f"{what}: not shown from {t_expect} s")
    else:
        need(len(keys) == 1, f"{what}: shown from the start needs one key")


def roots(doc):
    return doc["scenes"][doc.get("scene", 0)]["nodes"]


def parent_of(doc, node):
    found = [i for i, n in enumerate(doc["nodes"]) if node in n.get("children", [])]
    return found[0] if found else None


def check_helicopter_only(doc, binary, heli, store, args):
    need(heli is not None and store is None, "a helicopter file: the helicopter node alone")
    need("animations" not in doc, "an animation in a helicopter file")
    need(node_index(doc, "closest-points") is None and node_index(doc, "contact") is None,
         "markers in a helicopter file")
    need(roots(doc) == [heli], "the helicopter is not the scene's only root")
    need("translation" not in doc["nodes"][heli], "the helicopter is not at the origin")
    th = triangles_under(doc, binary, heli)
    need(th > 0, "no helicopter triangles")
    need(args.max_heli is None or th <= args.max_heli, f"{th} helicopter triangles")
    return [f"content=helicopter", f"heli_triangles={th}"]


def check_markers(doc, binary, chan, heli, t, args):
    """The markers' keys; in a store file at the scene's root, else the helicopter's children"""
    report = []
    for name in ("closest-points", "contact"):
        k = node_index(doc, name)
        if k is not None:
            where = k in roots(doc) if heli is None else parent_of(doc, k) == heli
            need(where, f"{name}: not at the {'root' if heli is None else 'helicopter'}")
    seg = node_index(doc, "closest-points")
    if args.min_distance is not None:
        need(seg is not None, "no closest-points node")
        m = doc["meshes"][doc["nodes"][seg]["mesh"]]
        lines = [p for p in m["primitives"] if p.get("mode") == 1]
        need(len(lines) == 1, "no LINES primitive in the closest-points mesh")
        _, ends = accessor(doc, binary, lines[0]["attributes"]["POSITION"])
        need(len(ends) == 2, "a segment has two points")
        length = float(np.linalg.norm(ends[1].astype(float) - ends[0]))
        need(abs(length - args.min_distance) <= args.distance_tol,
             f"segment {length} m, the summary's minimum {args.min_distance} m")
        step_key(doc, binary, chan, seg, args.t_min, t[0], "closest-points")
        report.append(f"segment_length={length:.9g}")
    else:
        need(seg is None, "a closest-points segment where none was expected")
    con = node_index(doc, "contact")
    if args.t_contact is not None:
        need(con is not None, "no contact marker")
        step_key(doc, binary, chan, con, args.t_contact, t[0], "contact")
        report.append("contact=1")
    else:
        need(con is None, "a contact marker where none was expected")
    return report


def check_tracks(doc, binary, chan, heli, store, args):
    need(args.csv is not None, "EXPORT.csv is needed for a file with the store")
    cols = read_csv(args.csv)
    cg = np.array([float(x) for x in args.cg.split(",")])
    t = cols["t_s"]
    if args.frame == "helicopter":
        pos, q = columns(cols, ["rel_x_heli_m", "rel_y_heli_m", "rel_z_heli_m"]), \
            columns(cols, ["rel_q_w", "rel_q_x", "rel_q_y", "rel_q_z"])
        need(heli is None or not any(k[0] == heli for k in chan),
             "the helicopter moves in the helicopter frame")
        need(heli is None or "translation" not in doc["nodes"][heli],
             "the helicopter is not at the origin")
    else:
        pos, q = columns(cols, ["store_x_ned_m", "store_y_ned_m", "store_z_ned_m"]), \
            columns(cols, ["store_q_w", "store_q_x", "store_q_y", "store_q_z"])
        hp = columns(cols, ["heli_x_ned_m", "heli_y_ned_m", "heli_z_ned_m"])
        hq = columns(cols, ["heli_q_w", "heli_q_x", "heli_q_y", "heli_q_z"])
        expect_track(doc, binary, chan, heli, t, hp, hq, "helicopter")
    origin = pos - quat_rotate(q, np.tile(cg, (len(t), 1)))
    tr, rq = expect_track(doc, binary, chan, store, t, origin, q, "store")
    if args.dump:
        with open(args.dump, "w") as f:
            for k in range(len(t)):
                f.write(" ".join(repr(float(x)) for x in [t[k], *tr[k], *rq[k]]) + "\n")
    return t


def check(args):
    doc, binary = read_glb(args.glb)
    check_container(doc, binary)
    chan = channels(doc)
    heli, store = node_index(doc, "helicopter"), node_index(doc, "store")
    if args.content == "helicopter":
        return check_helicopter_only(doc, binary, heli, store, args), doc, binary
    if args.content == "store":
        need(heli is None and store is not None, "a store file: a store node, no helicopter")
        need(store in roots(doc), "the store is not at the scene's root")
    else:
        need(heli is not None and store is not None, "no helicopter or store node")
    t = check_tracks(doc, binary, chan, heli, store, args)
    report = [f"samples={len(t)}"] + check_markers(doc, binary, chan, heli, t, args)
    th = triangles_under(doc, binary, heli) if heli is not None else 0
    ts = triangles_under(doc, binary, store)
    need(args.max_heli is None or th <= args.max_heli, f"{th} helicopter triangles")
    need(args.max_store is None or ts <= args.max_store, f"{ts} store triangles")
    report += [f"heli_triangles={th}", f"store_triangles={ts}"]
    return report, doc, binary


def floats(v):
    return ",".join(f"{float(x):.9g}" for x in np.asarray(v, dtype=np.float32))


def digest(doc, binary, k):
    _, x = accessor(doc, binary, k)
    return hashlib.sha256(x.astype(x.dtype.newbyteorder("<")).tobytes()).hexdigest()


def describe_mesh(doc, binary, i, n):
    p = doc["meshes"][n["mesh"]]["primitives"][0]
    mat = doc["materials"][p["material"]]
    pbr = mat.get("pbrMetallicRoughness", {})
    base = pbr.get("baseColorFactor", [1, 1, 1, 1])
    em = mat.get("emissiveFactor")
    return "\t".join(["mesh", n.get("name", str(i)), "material=" + mat.get("name", "-"),
                      "alpha_mode=" + mat.get("alphaMode", "-"), f"alpha={base[3]:.9g}",
                      "base=" + floats(base[:3]),
                      f"double_sided={int(mat.get('doubleSided', False))}",
                      "emissive=" + (floats(em) if em is not None else "-"),
                      "positions=" + digest(doc, binary, p["attributes"]["POSITION"])])


def describe(doc, binary):
    nodes = doc["nodes"]
    name = [n.get("name", str(i)) for i, n in enumerate(nodes)]
    scene = doc["scenes"][doc.get("scene", 0)]
    out = ["\t".join(["roots"] + [name[i] for i in scene["nodes"]]),
           "extras\t" + json.dumps(scene.get("extras", {}), sort_keys=True,
                                   separators=(",", ":"))]
    for i, n in enumerate(nodes):
        par = parent_of(doc, i)
        out.append("\t".join(["node", name[i], "parent=" + (name[par] if par is not None else "-"),
                              "translation=" + floats(n.get("translation", [0, 0, 0]))]))
        if "mesh" in n:
            out.append(describe_mesh(doc, binary, i, n))
    anims = doc.get("animations", [])
    out.append(f"animations\t{len(anims)}")
    for a in anims:
        for c in a["channels"]:
            s = a["samplers"][c["sampler"]]
            out.append("\t".join(["channel", name[c["target"]["node"]], c["target"]["path"],
                                  s.get("interpolation", "LINEAR"),
                                  f"count={doc['accessors'][s['input']]['count']}",
                                  "input=" + digest(doc, binary, s["input"]),
                                  "output=" + digest(doc, binary, s["output"]),
                                  "animation=" + a.get("name", "-")]))
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("glb")
    p.add_argument("csv", nargs="?")
    p.add_argument("--frame", choices=["helicopter", "ground"], default="helicopter")
    p.add_argument("--cg", default="0,0,0")
    p.add_argument("--min-distance", type=float)
    p.add_argument("--distance-tol", type=float, default=1e-3)
    p.add_argument("--t-min", type=float)
    p.add_argument("--t-contact", type=float)
    p.add_argument("--max-heli", type=int)
    p.add_argument("--max-store", type=int)
    p.add_argument("--content", choices=["all", "helicopter", "store"], default="all")
    p.add_argument("--dump")
    p.add_argument("--describe", action="store_true")
    args = p.parse_args()
    try:
        report, doc, binary = check(args)
        lines = describe(doc, binary) if args.describe else []
    except Failed as e:
        print(f"check_glb: {args.glb}: {e}")
        return 1
    print("\n".join(["ok " + " ".join(report)] + lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
