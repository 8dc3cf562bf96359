#!/usr/bin/env python3
"""Writes a stand-in for a helicopter model from a flight-simulator data set (issue 24), the
same model three ways, and what a loader must find in it:

  heli.ac     AC3D, metres, parts as named objects, some under group objects with a `loc`
  heli.obj    OBJ in millimetres, parts as `o NAME` (the first half) or `g NAME` (the rest)
  heli.gltf   glTF 2, metres, one named node and one named mesh per part, groups as parent
              nodes with a translation, the buffer embedded (base64)
  heli.parts  the oracle, one line per part (below)

Public flight-simulator models are licensed in ways the tests cannot ship, so this one has their
traits instead: 250 named parts (fuselage, boom, fins, skids, rotor, seats, pilots, 120
instruments, 40 lights, 20 glass panels, ...); closed parts, open ones (a canopy, doors, glass,
exhaust pipes), non-manifold ones (antennas of three fins on one edge: open too; brackets of two
boxes sharing an edge: closed), flat shells (a shadow plane, a main and a tail rotor disc each
drawn as one polygon), polygons of up to 32 sides, a part written in two pieces under one name
(light_040), line primitives (antenna wires on antenna_1), and the simulator's axes: x aft,
y up, z left (right-handed; in Jettison's helicopter axes `axes: [aft, up, left]`).

Every coordinate is a multiple of 2^-12 m below 16 m, so it is exact in float (which assimp
reads) and in the files' text, and every sum a node transform makes of them is exact too: the
model loads bit for bit the same from all three files, and its boxes are exact numbers.

heli.parts: a comment header, then per part (its triangles once polygons are split into fans,
its edges counted on vertices welded by exact position, as Jettison counts them):
  NAME TRIANGLES OPEN_EDGES NONMANIFOLD_EDGES FLAT XMIN YMIN ZMIN XMAX YMAX ZMAX
in file axes and metres (FLAT 1 for the three flat shells); then `lines N` (line primitives),
`triangles N`, `box XMIN YMIN ZMIN XMAX YMAX ZMAX` of the whole model.

Only the standard library: `python3 tools/make_sim_model.py OUTDIR`.
"""
import argparse
import base64
import math
import os
import struct

GRID = 4096.0  # coordinates are multiples of 1/GRID m


def snap(v):
    return round(v * GRID) / GRID


def pt(x, y, z):
    return (snap(x), snap(y), snap(z))


# ---- shapes: lists of polygons, each a list of points, outward by the right-hand rule ----


def box(c, h):
    (x, y, z), (a, b, d) = c, h
    v = [pt(x + sx * a, y + sy * b, z + sz * d) for sz in (-1, 1) for sy in (-1, 1)
         for sx in (-1, 1)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    return [[v[i] for i in f] for f in faces]


def ring_x(x, yc, zc, r, n):
    """n points about the x axis at station x, counter-clockwise seen from +x"""
    return [pt(x, yc + r * math.cos(2 * math.pi * i / n), zc + r * math.sin(2 * math.pi * i / n))
            for i in range(n)]


def prism_x(x0, x1, yc, zc, r0, r1, n, caps=True):
    """a tapered n-sided tube along x from x0 to x1 (x0 < x1), caps as one polygon each"""
    a, b = ring_x(x0, yc, zc, r0, n), ring_x(x1, yc, zc, r1, n)
    polys = [[a[i], a[(i + 1) % n], b[(i + 1) % n], b[i]] for i in range(n)]
    if caps:
        polys.append(list(reversed(a)))
        polys.append(list(b))
    return polys


def disc_y(xc, y, zc, r, n):
    """a horizontal n-gon, normal up (+y)"""
    return [[pt(xc + r * math.cos(2 * math.pi * i / n), y, zc - r * math.sin(2 * math.pi * i / n))
             for i in range(n)]]


def disc_z(xc, yc, z, r, n):
    """an n-gon in a plane z = const, normal +z (left)"""
    return [[pt(xc + r * math.cos(2 * math.pi * i / n), yc + r * math.sin(2 * math.pi * i / n), z)
             for i in range(n)]]


def bent_plate(x, y, z, w, h, side):
    """an open door: two panels meeting at a crease, not in one plane"""
    s = 1 if side > 0 else -1
    p = [pt(x, y, z), pt(x + w, y, z), pt(x + w, y + h, z + s * 0.05), pt(x, y + h, z + s * 0.05)]
    q = [pt(x, y + h, z + s * 0.05), pt(x + w, y + h, z + s * 0.05), pt(x + w, y + 2 * h, z),
         pt(x, y + 2 * h, z)]
    return [p if s > 0 else p[::-1], q if s > 0 else q[::-1]]


def fins(x, y, z, h, w):
    """three fins on one vertical edge: the edge is non-manifold, the fins open"""
    base, top = pt(x, y, z), pt(x, y + h, z)
    polys = []
    for k in range(3):
        t = 2 * math.pi * k / 3
        d = (w * math.cos(t), 0, w * math.sin(t))
        polys.append([base, pt(x + d[0], y, z + d[2]), pt(x + d[0], y + h, z + d[2]), top])
    return polys


def bracket(x, y, z, a):
    """two cubes sharing one edge: closed, one non-manifold edge"""
    return box((x, y, z), (a, a, a)) + box((x + 2 * a, y + 2 * a, z), (a, a, a))


def canopy(x0, x1, y, r, n):
    """the upper half of a tube, no ends: open"""
    polys = []
    ring0 = [pt(x0, y + r * math.sin(math.pi * i / n), r * math.cos(math.pi * i / n))
             for i in range(n + 1)]
    ring1 = [pt(x1, p[1], p[2]) for p in ring0]
    for i in range(n):
        polys.append([ring0[i + 1], ring0[i], ring1[i], ring1[i + 1]])
    return polys


def glass(x, y, z, w):
    """a slightly curved open panel of 2 x 2 quads"""
    g = [[pt(x + i * w / 2, y + j * w / 2, z + (0.01 if i == 1 and j == 1 else 0.0))
          for i in range(3)] for j in range(3)]
    return [[g[j][i], g[j][i + 1], g[j + 1][i + 1], g[j + 1][i]]
            for j in range(2) for i in range(2)]


# ---- the model ----


def add(parts, name, polys, group=None, lines=None):
    parts.append({"name": name, "polys": polys, "group": group, "lines": lines or []})


def model():
    parts = []
    add(parts, "fuselage", prism_x(-4.0, 4.5, 1.5, 0.0, 1.1, 1.0, 8))
    add(parts, "tailboom", prism_x(4.5, 10.0, 1.9, 0.0, 0.45, 0.2, 8))
    add(parts, "fin", box((9.8, 2.8, 0.0), (0.4, 0.8, 0.04)))
    for s, side in ((1, "left"), (-1, "right")):
        add(parts, "stab_" + side, box((8.5, 1.9, s * 0.9), (0.25, 0.03, 0.5)))
        add(parts, "skid_" + side, prism_x(-2.5, 2.5, 0.1, s * 1.2, 0.05, 0.05, 6))
        add(parts, "door_" + side, bent_plate(-1.5, 0.8, s * 1.15, 1.0, 0.5, s))
        add(parts, "exhaust_" + side, prism_x(2.0, 2.8, 2.7, s * 0.5, 0.12, 0.1, 8, caps=False))
    add(parts, "crosstube_front", box((-1.5, 0.35, 0.0), (0.04, 0.04, 1.2)))
    add(parts, "crosstube_aft", box((1.5, 0.35, 0.0), (0.04, 0.04, 1.2)))
    add(parts, "shadow", [[pt(-6.0, 0.0, 3.0), pt(-6.0, 0.0, -3.0), pt(11.0, 0.0, -3.0),
                           pt(11.0, 0.0, 3.0)]])
    add(parts, "canopy", canopy(-4.0, -2.5, 2.0, 0.9, 6))
    # the rotor head, as a group 3.25 m above the floor (a node transform in AC3D and glTF)
    add(parts, "main_rotor_disc", disc_y(0.0, 0.3, 0.0, 5.0, 32), group="rotor")
    add(parts, "hub", box((0.0, 0.1, 0.0), (0.2, 0.1, 0.2)), group="rotor")
    for k in range(4):
        t = math.pi / 2 * k
        c = (2.6 * math.cos(t), 0.15, 2.6 * math.sin(t))
        h = (2.3 * abs(math.cos(t)) + 0.15 * abs(math.sin(t)), 0.02,
             2.3 * abs(math.sin(t)) + 0.15 * abs(math.cos(t)))
        add(parts, "blade_%d" % (k + 1), box(c, h), group="rotor")
    add(parts, "tail_rotor_disc", disc_z(9.9, 2.9, -0.3, 0.9, 16))
    wires = [(pt(5.0, 3.4, 0.0), pt(8.0, 2.6, 0.0)), (pt(5.0, 3.4, 0.0), pt(5.0, 3.0, 0.3))]
    for k in range(6):
        add(parts, "antenna_%d" % (k + 1), fins(-3.0 + 1.5 * k, 3.0, 0.0, 0.3, 0.06),
            lines=wires if k == 0 else None)
    for k in range(4):
        add(parts, "bracket_%d" % (k + 1), bracket(-1.0 + 0.7 * k, 0.5, 0.6, 0.05))
    for k in range(8):
        add(parts, "seat_%d" % (k + 1), box((-2.0 + 0.9 * (k // 2), 0.9, 0.5 - (k % 2)),
                                            (0.25, 0.3, 0.25)), group="cabin")
    for k in range(2):
        add(parts, "pilot_%d" % (k + 1), prism_x(-3.2, -2.8, 1.5, 0.5 - k, 0.2, 0.18, 8),
            group="cabin")
    for k in range(120):
        add(parts, "instrument_%03d" % (k + 1),
            box((-3.5, 1.2 + 0.08 * (k // 20), -0.8 + 0.08 * (k % 20)), (0.02, 0.03, 0.03)),
            group="cabin")
    for k in range(39):
        add(parts, "light_%03d" % (k + 1),
            prism_x(-3.8 + 0.35 * k, -3.75 + 0.35 * k, 3.0, 0.9, 0.03, 0.03, 8))
    for k in range(20):
        add(parts, "glass_%03d" % (k + 1), glass(-3.9 + 0.4 * k, 2.3, 1.08, 0.3))
    for k in range(28):
        add(parts, "panel_%03d" % (k + 1), box((-3.0 + 0.25 * k, 0.05, -0.9), (0.1, 0.04, 0.1)))
    # one part written as two pieces with the same name: one part, both pieces
    add(parts, "light_040", prism_x(-3.9, -3.85, 2.6, -0.9, 0.03, 0.03, 8))
    light_b = prism_x(9.9, 9.95, 3.7, 0.0, 0.03, 0.03, 8)
    return parts, light_b


GROUP_LOC = {"rotor": (0.0, 3.25, 0.0), "cabin": (0.0, 0.25, 0.0)}  # on the grid


def placed(part):
    """the part's polygons in the file's world axes (its group's translation added)"""
    t = GROUP_LOC.get(part["group"], (0.0, 0.0, 0.0))
    return [[tuple(p[i] + t[i] for i in range(3)) for p in poly] for poly in part["polys"]]


# ---- the oracle ----


def edge_counts(polys):
    """open and non-manifold edges of the fans, on exactly welded vertices"""
    uses = {}
    for poly in polys:
        for i in range(1, len(poly) - 1):
            tri = (poly[0], poly[i], poly[i + 1])
            for k in range(3):
                e = tuple(sorted((tri[k], tri[(k + 1) % 3])))
                uses[e] = uses.get(e, 0) + 1
    return (sum(1 for n in uses.values() if n == 1), sum(1 for n in uses.values() if n > 2))


def oracle(parts, light_b, path):
    lines = ["# name triangles open_edges nonmanifold_edges flat xmin ymin zmin xmax ymax zmax",
             "# file axes: x aft, y up, z left; metres"]
    lo, hi, total = [math.inf] * 3, [-math.inf] * 3, 0
    for part in parts:
        polys = placed(part)
        if part["name"] == "light_040":
            polys = polys + light_b
        pts = [p for poly in polys for p in poly]
        plo = [min(p[i] for p in pts) for i in range(3)]
        phi = [max(p[i] for p in pts) for i in range(3)]
        lo = [min(lo[i], plo[i]) for i in range(3)]
        hi = [max(hi[i], phi[i]) for i in range(3)]
        tris = sum(len(poly) - 2 for poly in polys)
        total += tris
        op, nm = edge_counts(polys)
        flat = int(part["name"] in ("shadow", "main_rotor_disc", "tail_rotor_disc"))
        lines.append("%s %d %d %d %d %s" % (part["name"], tris, op, nm, flat,
                                            " ".join(repr(v) for v in plo + phi)))
    n_lines = sum(len(p["lines"]) for p in parts)
    lines += ["lines %d" % n_lines, "triangles %d" % total,
              "box " + " ".join(repr(v) for v in lo + hi)]
    write_text(path, "\n".join(lines) + "\n")


# ---- writers ----


def write_text(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def num(v):
    return repr(float(v))


def ac_object(out, name, polys, lines, loc, glassy):
    verts, index = [], {}
    for p in [p for poly in polys for p in poly] + [p for seg in lines for p in seg]:
        if p not in index:
            index[p] = len(verts)
            verts.append(p)
    out.append("OBJECT poly")
    out.append('name "%s"' % name)
    if loc is not None:
        out.append("loc %s %s %s" % tuple(num(v) for v in loc))
    out.append("numvert %d" % len(verts))
    out += ["%s %s %s" % tuple(num(c) for c in p) for p in verts]
    out.append("numsurf %d" % (len(polys) + len(lines)))
    for poly in polys:
        out += ["SURF 0x30" if glassy else "SURF 0x10", "mat %d" % (1 if glassy else 0),
                "refs %d" % len(poly)]
        out += ["%d 0 0" % index[p] for p in poly]
    for seg in lines:  # a line strip: not a facet
        out += ["SURF 0x2", "mat 0", "refs 2"] + ["%d 0 0" % index[p] for p in seg]
    out.append("kids 0")


def write_ac(parts, light_b, path):
    out = ["AC3Db",
           'MATERIAL "paint" rgb 0.6 0.6 0.55  amb 0.2 0.2 0.2  emis 0 0 0  spec 0.2 0.2 0.2  '
           'shi 10  trans 0',
           'MATERIAL "glass" rgb 0.5 0.7 0.9  amb 0.2 0.2 0.2  emis 0 0 0  spec 0.8 0.8 0.8  '
           'shi 60  trans 0.6']
    top = [p for p in parts if p["group"] is None]
    groups = [g for g in GROUP_LOC if any(p["group"] == g for p in parts)]
    out += ["OBJECT world", "kids %d" % (len(top) + len(groups) + 1)]
    for part in top:
        ac_object(out, part["name"], part["polys"], part["lines"], None,
                  part["name"].startswith(("glass", "main_rotor", "tail_rotor")))
    for g in groups:
        kids = [p for p in parts if p["group"] == g]
        out += ["OBJECT group", 'name "%s"' % g, "loc %s %s %s" % tuple(num(v) for v in
                                                                     GROUP_LOC[g]),
                "kids %d" % len(kids)]
        for part in kids:
            ac_object(out, part["name"], part["polys"], [], None,
                      part["name"].startswith("main_rotor"))
    # the second piece of light_040, as an object of that name moved by its loc
    off = (0.0, 1.0, 0.0)
    ac_object(out, "light_040", [[tuple(p[i] - off[i] for i in range(3)) for p in poly]
                                 for poly in light_b], [], off, False)
    write_text(path, "\n".join(out) + "\n")


def write_obj(parts, light_b, path):
    """in millimetres; vertices written before the faces of each part"""
    out = ["# a flight-simulator-like helicopter, x aft, y up, z left, millimetres"]
    count = [0]

    def emit(polys, lines):
        base = count[0]
        pts = [p for poly in polys for p in poly] + [p for seg in lines for p in seg]
        out.extend("v %s %s %s" % tuple(num(c * 1000.0) for c in p) for p in pts)
        k = base + 1
        for poly in polys:
            out.append("f " + " ".join(str(k + i) for i in range(len(poly))))
            k += len(poly)
        for _ in lines:
            out.append("l %d %d" % (k, k + 1))
            k += 2
        count[0] = k - 1

    for n, part in enumerate(parts):
        out.append(("o " if n < len(parts) // 2 else "g ") + part["name"])
        if part["name"].startswith("glass"):
            out.append("usemtl glass")
        emit(placed(part), part["lines"])
        if part["name"] == "tail_rotor_disc":  # the second piece of light_040, out of order
            out.append("g light_040")
            emit(light_b, [])
    write_text(path, "\n".join(out) + "\n")


class Buffer:
    def __init__(self):
        self.data = bytearray()
        self.views, self.accessors = [], []

    def accessor(self, blob, count, kind, ctype, target, extra=None):
        while len(self.data) % 4:
            self.data.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(blob),
                           "target": target})
        self.data += blob
        acc = {"bufferView": len(self.views) - 1, "componentType": ctype, "count": count,
               "type": kind}
        acc.update(extra or {})
        self.accessors.append(acc)
        return len(self.accessors) - 1


def gltf_mesh(buf, name, polys, lines, shift):
    pts = [tuple(p[i] - shift[i] for i in range(3)) for poly in polys for p in poly]
    seg_pts = [tuple(p[i] - shift[i] for i in range(3)) for seg in lines for p in seg]
    allp = pts + seg_pts
    blob = b"".join(struct.pack("<3f", *p) for p in allp)
    lo = [min(p[i] for p in allp) for i in range(3)]
    hi = [max(p[i] for p in allp) for i in range(3)]
    pos = buf.accessor(blob, len(allp), "VEC3", 5126, 34962, {"min": lo, "max": hi})
    idx, k = [], 0
    for poly in polys:  # fans from the first vertex, as Jettison splits polygons
        idx += [v for i in range(1, len(poly) - 1) for v in (k, k + i, k + i + 1)]
        k += len(poly)
    prims = [{"attributes": {"POSITION": pos}, "mode": 4,
              "indices": buf.accessor(struct.pack("<%dI" % len(idx), *idx), len(idx), "SCALAR",
                                      5125, 34963)}]
    if lines:
        li = list(range(len(pts), len(allp)))
        prims.append({"attributes": {"POSITION": pos}, "mode": 1,
                      "indices": buf.accessor(struct.pack("<%dI" % len(li), *li), len(li),
                                              "SCALAR", 5125, 34963)})
    return {"name": name, "primitives": prims}


def write_gltf(parts, light_b, path):
    import json
    buf, nodes, meshes = Buffer(), [{"name": "helicopter", "children": []}], []

    def node(name, polys, lines, parent, shift=(0.0, 0.0, 0.0)):
        meshes.append(gltf_mesh(buf, name, polys, lines, shift))
        n = {"name": name, "mesh": len(meshes) - 1}
        if shift != (0.0, 0.0, 0.0):
            n["translation"] = list(shift)
        nodes.append(n)
        nodes[parent]["children"].append(len(nodes) - 1)

    group_node = {}
    for g, t in GROUP_LOC.items():
        nodes.append({"name": g, "translation": list(t), "children": []})
        nodes[0]["children"].append(len(nodes) - 1)
        group_node[g] = len(nodes) - 1
    for part in parts:
        parent = group_node.get(part["group"], 0)
        node(part["name"], part["polys"], part["lines"], parent)
    node("light_040", light_b, [], 0, shift=(0.0, 1.0, 0.0))
    doc = {"asset": {"version": "2.0", "generator": "jettison tools/make_sim_model.py"},
           "scene": 0, "scenes": [{"nodes": [0]}], "nodes": nodes, "meshes": meshes,
           "accessors": buf.accessors, "bufferViews": buf.views,
           "buffers": [{"byteLength": len(buf.data),
                        "uri": "data:application/octet-stream;base64," +
                               base64.b64encode(bytes(buf.data)).decode("ascii")}]}
    write_text(path, json.dumps(doc, indent=1) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    parts, light_b = model()
    assert len(parts) == 250, len(parts)
    write_ac(parts, light_b, os.path.join(a.outdir, "heli.ac"))
    write_obj(parts, light_b, os.path.join(a.outdir, "heli.obj"))
    write_gltf(parts, light_b, os.path.join(a.outdir, "heli.gltf"))
    oracle(parts, light_b, os.path.join(a.outdir, "heli.parts"))


if __name__ == "__main__":
    main()
