#!/usr/bin/python3
"""`jettison report` in a real browser: Debian's headless Chromium driven by python3-selenium.

Makes the built-in example's run (`jettison example`, `jettison run`: 240 states in the series
`part-full` and `empty`) and its report (`jettison report RUN`), opens the report from disk
(file://) and checks:

  - the front page and every state page: no console error (SEVERE: a script error, a resource
    that failed to load), every local link and image there on disk, every image decoded
    (naturalWidth > 0), nothing fetched from the network;
  - the front page's table: one row per state of the summaries (RUN/summary-*.csv), the d_pass
    column's values those of the summaries (0 for a state with a contact, as report_front.c's
    write_row writes it), sorting by d_pass ascending and descending (no figure last either way);
  - with scripts off, the same table with all its rows (the report reads without scripts), and
    every state page's links and images;
  - each kind of state page (series, verdict) with scripts on: its 3D view ready
    (window.jtViewer), a frame that is not blank; on a collision's page the store where the
    stored trajectory puts it: with a known camera (jtViewer.setCamera), the helicopter hidden
    (jtViewer.showHelicopter), at three stored sample times (jtViewer.setTime), the box of the
    store's orange pixels against the box of the store mesh's vertices (from the page's own GLB,
    states/<name>/store.js) moved by the exported pose (`jettison export`, the rel_* columns)
    and projected by the same camera, to a few pixels;
  - the helicopter the pages share (assets/helicopter-<k>.js) against `jettison view` of each
    page's state.

The report is asked for three pages (--states, pick_states: a collision, a margin, the other
series' closest pass) to keep the test near 30 s; `--states worst:10` checks the default's 38.
Bugs found and not fixed yet are KNOWN_BUGS: their checks print xfail instead of failing.

The canvas is read with toDataURL (the renderer keeps its drawing buffer) and decoded here
(zlib and numpy: a PNG decoder of our own, below). With --screenshots DIR it also saves the
front page and the state page's 3D view as DIR/report-front.png and DIR/report-state.png
(tools/readme-images.sh); with --run RUN it reports that run (into SCRATCH/report) instead of
making one.

Without python3-selenium, chromium, chromium-driver or libjs-three it skips (exit 77), unless
JT_REQUIRE_BROWSER=1, where it fails.

usage: test_report_browser.py JETTISON SCRATCH [--run RUN] [--states SPEC] [--screenshots DIR]
"""
import argparse
import base64
import csv
import glob
import importlib.util
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time
import urllib.parse
import zlib

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
THREE = "/usr/share/javascript/three/build/three.min.js"
# WebGL without a GPU: ANGLE on SwiftShader (software Vulkan), asked for. Without flags (or with
# --disable-gpu) Chromium 156 still falls back to it but warns that the automatic fallback is
# deprecated; --use-gl=swiftshader, the old flag, leaves no WebGL context at all.
WEBGL_FLAGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
CLEAR = (0xEE, 0xF1, 0xF4)  # viewer.js: renderer.setClearColor(0xeef1f4)
SERIES = "empty"  # the series whose states collide in the example (its tank pitches up)
PREFERRED = "empty-72"  # the README's state (90 kt, 1000 ft/min descent), when it has a page
POSE_TOL_PX = 3.0  # the store's pixel box against its projected vertices
FOV_DEG = 30.0
# The store's reference point is its c.g. in the example's drop case (store.cg_offset is the
# polar's point; clearance.store.origin moves the mesh itself): jt_run_data_store_cg is 0 and
# the store node's translation is its c.g. (docs/gltf.md: r_ref = r_cg - R cg_store). Checked
# below against the file's own first keyframe.
CG_STORE = (0.0, 0.0, 0.0)

# Bugs of the report found by this test, not fixed yet: their checks print "xfail" and pass
# until the key is removed here (then they fail while the bug is there).
KNOWN_BUGS = {}
SUMMARIES = {}  # (series, state) -> its row of RUN/summary-<series>.csv
failures = []
started = time.time()


def log(msg):
    print("[%5.1f s] %s" % (time.time() - started, msg), flush=True)


def check(name, cond, detail="", known=None):
    """One assertion: printed, collected; the test fails at the end if any failed. known: the
    key of a bug of KNOWN_BUGS, reported (xfail) and not failed while it is listed there."""
    if not cond and known in KNOWN_BUGS:
        print("xfail %s: %s\n      known bug: %s" % (name, detail, KNOWN_BUGS[known]), flush=True)
        return cond
    if cond and known in KNOWN_BUGS:
        print("XPASS %s: the known bug seems fixed: remove '%s' from KNOWN_BUGS" % (name, known),
              flush=True)
        return cond
    print(("ok   " if cond else "FAIL ") + name + ("" if cond or not detail else ": " + detail),
          flush=True)
    if not cond:
        failures.append(name + (": " + detail if detail else ""))
    return cond


def fatal(msg):
    print("FAIL " + msg, flush=True)
    sys.exit(1)


def skip_or_fail(msg):
    if os.environ.get("JT_REQUIRE_BROWSER") == "1":
        fatal(msg + " (JT_REQUIRE_BROWSER=1: not skipped)")
    print("skipped: " + msg, flush=True)
    sys.exit(77)


# ---- prerequisites ---------------------------------------------------------------------------

def prerequisites():
    missing = [pkg for mod, pkg in (("selenium", "python3-selenium"), ("numpy", "python3-numpy"))
               if importlib.util.find_spec(mod) is None]
    for path, pkg in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver"),
                      (THREE, "libjs-three")):
        if not os.path.exists(path):
            missing.append("%s (%s)" % (pkg, path))
    if missing:
        skip_or_fail("no " + ", ".join(missing) + ": the report's browser test needs them")


# ---- the run and the report ------------------------------------------------------------------

def jettison(exe, *args, timeout=600):
    t0 = time.time()
    r = subprocess.run([exe, *args], capture_output=True, text=True, timeout=timeout)
    if r.returncode != 0:
        fatal("jettison %s: exit %d\n%s%s" % (" ".join(args), r.returncode, r.stdout, r.stderr))
    log("jettison %s (%.1f s)" % (" ".join(args), time.time() - t0))
    return r.stdout


def make_run(exe, scratch, run):
    """The example's run in SCRATCH/demo/results, or the run given (--run)."""
    if run is not None:
        os.makedirs(scratch, exist_ok=True)
        return run
    if os.path.isdir(scratch):
        shutil.rmtree(scratch)  # our own scratch folder, from an earlier pass
    os.makedirs(scratch)
    demo = os.path.join(scratch, "demo")
    jettison(exe, "example", demo)
    jettison(exe, "run", os.path.join(demo, "case.yaml"))
    return os.path.join(demo, "results")


def pick_states(summaries):
    """The pages the test asks for: a collision of SERIES (the README's state when it is one),
    a margin, and the closest pass of another series (a clear state with its closest points):
    three kinds of page, both series' helicopters. (The default, worst:10 and every state that
    is not clear, is 38 pages here, each about a second to write and to open: --states worst:10
    checks them all, in about twice the time.)"""
    def first(pred):
        keys = sorted(k for k, r in summaries.items() if pred(k, r))
        return keys[0] if keys else None
    coll = (SERIES, int(PREFERRED.split("-")[-1]))
    if summaries.get(coll, {}).get("result") != "collision":
        coll = first(lambda k, r: k[0] == SERIES and r["result"] == "collision")
    margin = first(lambda k, r: k[0] == SERIES and r["result"] == "margin")
    others = [(number(r["d_pass_m"]), k) for k, r in summaries.items()
              if k[0] != SERIES and number(r["d_pass_m"]) is not None]
    other = min(others)[1] if others else None
    if coll is None:
        fatal("no collision in series %s of the run: the test needs one" % SERIES)
    return ",".join("%s:%d" % k for k in (coll, margin, other) if k is not None)


def make_report(exe, run, scratch, given_run, states):
    args = ["report", run]
    if given_run:  # another's run folder: the report in our scratch folder
        report = os.path.join(scratch, "report")
        args += ["-o", report]
    else:
        report = os.path.join(run, "report")  # the default folder
    if states:
        args += ["--states", states]
    jettison(exe, *args)
    if not os.path.isfile(os.path.join(report, "index.html")):
        fatal("jettison report wrote no %s/index.html" % report)
    return report


def read_summaries(run):
    """{(series, state): row} from RUN/summary-<series>.csv, in the files' order."""
    rows = {}
    files = sorted(glob.glob(os.path.join(run, "summary-*.csv")))
    if not files:
        fatal("no summary CSV in " + run)
    for path in files:
        series = os.path.basename(path)[len("summary-"):-len(".csv")]
        with open(path, newline="", encoding="utf-8") as f:
            for row in csv.DictReader(f):
                rows[(series, int(row["state"]))] = row
    return rows


def number(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def expected_d_pass(row):
    """The front page's d_pass: 0 for a state with a contact (write_row: isfinite(t_contact)),
    else the summary's d_pass_m, no figure when it has none."""
    if number(row.get("t_first_contact_s")) is not None:
        return 0.0
    return number(row.get("d_pass_m"))


# ---- the browser -----------------------------------------------------------------------------

def browser(scripts=True):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    o = webdriver.ChromeOptions()
    o.binary_location = CHROMIUM
    # --no-sandbox: CI runs as root, where Chromium's sandbox refuses to start. Nothing relaxes
    # file:// (no --allow-file-access-from-files): the report must open as a user's browser
    # opens it.
    for a in ["--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1280,900",
              "--hide-scrollbars", "--force-device-scale-factor=1", "--disable-extensions",
              "--no-first-run", "--disable-background-networking", *WEBGL_FLAGS]:
        o.add_argument(a)
    if not scripts:
        o.add_argument("--blink-settings=scriptEnabled=false")
        o.add_experimental_option(
            "prefs", {"profile.managed_default_content_settings.javascript": 2})
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    try:
        d = webdriver.Chrome(service=Service(CHROMEDRIVER), options=o)
    except Exception as e:  # noqa: BLE001 (selenium raises several kinds)
        fatal("cannot start headless Chromium through chromedriver: %s" % e)
    d.set_page_load_timeout(60)
    d.set_script_timeout(60)
    # the page's viewport exactly 1280x900 CSS pixels at 1 device pixel each (the screenshots)
    d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                      {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False})
    return d


def file_url(path):
    return "file://" + urllib.parse.quote(os.path.abspath(path))


def url_path(url):
    """The file a file:// URL names (no query, no fragment); None for another scheme."""
    u = urllib.parse.urlsplit(url)
    return urllib.parse.unquote(u.path) if u.scheme == "file" else None


def open_page(d, path):
    d.get(file_url(path))
    for _ in range(200):
        if d.execute_script("return document.readyState") == "complete":
            break
        time.sleep(0.05)


RESOURCES_JS = """
var out = [];
document.querySelectorAll('a[href], img[src], script[src], link[href]').forEach(function (e) {
  out.push({tag: e.tagName.toLowerCase(), attr: e.getAttribute(e.tagName === 'A' ||
            e.tagName === 'LINK' ? 'href' : 'src'), url: e.href || e.src,
            complete: e.tagName === 'IMG' ? e.complete : true,
            width: e.tagName === 'IMG' ? e.naturalWidth : -1});
});
return out;
"""


def resource_problems(d, want_images):
    """The page's links and resources: each a local file that exists, each image decoded.
    Returns (problems, resources, images)."""
    for _ in range(100):  # images decode after the load event on a slow machine
        res = d.execute_script(RESOURCES_JS)
        if all(r["complete"] for r in res):
            break
        time.sleep(0.05)
    problems, images = [], 0
    for r in res:
        path = url_path(r["url"])
        if path is None:
            if r["tag"] != "a":
                problems.append("%s %s fetched from the network" % (r["tag"], r["url"]))
            continue
        if not os.path.exists(path):
            problems.append("%s %s: no such file %s" % (r["tag"], r["attr"], path))
        if r["tag"] == "img":
            images += 1
            if not r["width"] > 0:
                problems.append("img %s not decoded (naturalWidth %s)" % (r["attr"], r["width"]))
    if images < want_images:
        problems.append("%d images, expected %d or more" % (images, want_images))
    return problems, res, images


def console_problems(d, warnings):
    """The page's console so far: SEVERE entries (script errors, failed loads) are problems;
    the warnings are counted, listed once at the end, not failed."""
    entries = d.get_log("browser")
    for e in entries:
        if e.get("level") == "WARNING":
            msg = re.sub(r"^\S+ \d+:\d+ ", "", e["message"])
            warnings[msg] = warnings.get(msg, 0) + 1
    return ["console: " + e["message"] for e in entries if e.get("level") == "SEVERE"]


def check_page(d, label, warnings, want_images):
    """No console error, every link and resource on disk, every image decoded: one check."""
    problems, res, images = resource_problems(d, want_images)
    problems = console_problems(d, warnings) + problems
    check("%s: no console error, its %d links and resources on disk, its %d images decoded"
          % (label, len(res), images), not problems, "\n    " + "\n    ".join(problems))
    return res


TABLE_JS = """
var t = document.getElementById('state-table');
if (!t) return null;
var heads = Array.prototype.map.call(t.tHead.rows[0].cells, function (c) { return c.id; });
var col = heads.indexOf('col-d_pass');
return {col: col, heads: heads, rows: Array.prototype.map.call(t.tBodies[0].rows, function (r) {
  var link = r.cells[1].querySelector('a');
  var v = col >= 0 ? r.cells[col].getAttribute('data-v') : null;
  return [r.getAttribute('data-series'), r.cells[1].textContent.trim(), v,
          r.getAttribute('data-verdict'), link ? link.getAttribute('href') : null];
})};
"""


def read_table(d):
    t = d.execute_script(TABLE_JS)
    if t is None:
        return None
    rows = []
    for series, state, v, verdict, href in t["rows"]:
        rows.append({"key": (series, int(state)), "v": None if v is None else float(v),
                     "verdict": verdict, "href": href})
    return t["col"], rows


def check_table(d, summaries, page):
    got = read_table(d)
    if not check(page + ": the table #state-table is there", got is not None):
        return None
    col, rows = got
    keys = [r["key"] for r in rows]
    check(page + ": one row per state of the summaries (%d rows, %d in the CSVs)"
          % (len(rows), len(summaries)),
          len(rows) == len(summaries) and set(keys) == set(summaries),
          "missing %s, extra %s" % (sorted(set(summaries) - set(keys))[:5],
                                    sorted(set(keys) - set(summaries))[:5]))
    check(page + ": the header #col-d_pass is there", col >= 0)
    return rows


def check_d_pass_values(rows):
    bad = []
    for r in rows:
        want = expected_d_pass(SUMMARIES[r["key"]])
        got = r["v"]
        if (want is None) != (got is None) or (
                want is not None and abs(got - want) > 1e-12 + 1e-8 * abs(want)):
            bad.append("%s:%d: data-v %s, summary %s" % (r["key"][0], r["key"][1], got, want))
    check("front page: each row's d_pass (data-v) is its summary's d_pass_m, 0 with a contact "
          "(%d rows, %d without a figure)" % (len(rows), sum(r["v"] is None for r in rows)),
          not bad, "; ".join(bad[:6]))


def sorted_rows(rows, descending):
    """The order report.js must give: numbers ascending or descending, no figure last, ties in
    the table's own order."""
    def key(p):
        v = p[1]["v"]
        return (v is None, 0.0 if v is None else (-v if descending else v), p[0])
    keyed = sorted(enumerate(rows), key=key)
    return [r["key"] for _, r in keyed]


def check_sorting(d, rows):
    from selenium.webdriver.common.by import By
    head = d.find_element(By.ID, "col-d_pass")
    for descending, name in ((False, "ascending"), (True, "descending")):
        head.click()
        after = read_table(d)[1]
        order = [r["key"] for r in after]
        want = sorted_rows(rows, descending)
        first_bad = next((k for k in range(len(order)) if order[k] != want[k]), None)
        # the CSV's own figures, in the clicked order: monotone, no figure last
        vals = [expected_d_pass(SUMMARIES[k]) for k in order]
        nums = [v for v in vals if v is not None]
        monotone = all((a >= b) if descending else (a <= b) for a, b in zip(nums, nums[1:]))
        last = vals[len(nums):] == [None] * (len(vals) - len(nums))
        check("front page: clicking d_pass sorts the rows %s (%d rows, no figure last)"
              % (name, len(order)),
              first_bad is None and monotone and last and
              head.get_attribute("aria-sort") == name,
              "row %s is %s, expected %s; summary d_pass in that order monotone %s, "
              "no figure last %s; aria-sort %s"
              % (first_bad, order[first_bad] if first_bad is not None else "-",
                 want[first_bad] if first_bad is not None else "-", monotone, last,
                 head.get_attribute("aria-sort")))


def check_no_figure_last(d, rows):
    """The example has a d_pass in every row (0 for a contact): three rows lose theirs in the
    page (their data-v removed, as a state without a closest pass is written), and sort last
    both ways, in the table's order."""
    from selenium.webdriver.common.by import By
    col = d.execute_script("return Array.prototype.map.call(document.getElementById("
                           "'state-table').tHead.rows[0].cells, function (c) { return c.id; })"
                           ".indexOf('col-d_pass')")
    blank = [rows[k]["key"] for k in (0, len(rows) // 2, len(rows) - 1)]
    d.execute_script("""
      var t = document.getElementById('state-table'), col = arguments[0], keys = arguments[1];
      Array.prototype.forEach.call(t.tBodies[0].rows, function (r) {
        keys.forEach(function (k) {
          if (r.getAttribute('data-series') === k[0] &&
              r.cells[1].textContent.trim() === String(k[1]))
            r.cells[col].removeAttribute('data-v');
        });
      });""", col, [list(k) for k in blank])
    edited = [dict(r, v=None) if r["key"] in blank else r for r in rows]
    head = d.find_element(By.ID, "col-d_pass")
    for _ in range(2):
        head.click()
        name = head.get_attribute("aria-sort")
        order = [r["key"] for r in read_table(d)[1]]
        want = sorted_rows(edited, name == "descending")
        check("front page: rows without a d_pass sort last, %s (%s)"
              % (name, ", ".join("%s:%d" % k for k in blank)),
              order == want and order[-3:] == blank,
              "the last rows are %s, expected %s" % (order[-4:], want[-4:]))


# ---- PNG (the canvas' toDataURL) -------------------------------------------------------------

def decode_png(data):
    """An 8-bit RGB or RGBA PNG, not interlaced, to an (h, w, 4) uint8 array (zlib, numpy)."""
    import numpy as np
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, ihdr = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack_from(">I4s", data, pos)
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = ihdr
    if depth != 8 or ctype not in (2, 6) or interlace != 0:
        raise ValueError("PNG of depth %d, colour type %d, interlace %d: not decoded here"
                         % (depth, ctype, interlace))
    bpp = 4 if ctype == 6 else 3
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
    raw = raw.reshape(h, 1 + w * bpp)
    out = np.zeros((h, w * bpp), dtype=np.uint8)
    prev = np.zeros(w * bpp, dtype=np.int32)
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = line
        elif f == 1:  # Sub: a running sum per channel
            cur = np.cumsum(line.reshape(w, bpp), axis=0).reshape(-1) & 255
        elif f == 2:  # Up
            cur = (line + prev) & 255
        elif f in (3, 4):  # Average, Paeth: each byte needs the one just decoded
            cur = line.copy()
            up = prev
            for x in range(w * bpp):
                a = int(cur[x - bpp]) if x >= bpp else 0
                b = int(up[x])
                if f == 3:
                    cur[x] = (cur[x] + ((a + b) >> 1)) & 255
                else:
                    c = int(up[x - bpp]) if x >= bpp else 0
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                    cur[x] = (cur[x] + pred) & 255
        else:
            raise ValueError("PNG filter %d" % f)
        out[y] = cur
        prev = cur
    img = out.reshape(h, w, bpp)
    if bpp == 3:
        img = np.concatenate([img, np.full((h, w, 1), 255, np.uint8)], axis=2)
    return img


def canvas_image(d):
    url = d.execute_script("return document.getElementById('view3d').toDataURL('image/png')")
    if not url.startswith("data:image/png;base64,"):
        fatal("the canvas gave no PNG (%s...)" % url[:40])
    return decode_png(base64.b64decode(url.split(",", 1)[1]))


def store_mask(img):
    """The store's orange (baseColor 1.0, 0.42, 0.0, lit): red well above blue, green between;
    the background, the greys of the helicopter, the red and magenta markers are not."""
    import numpy as np
    r, g, b = (img[..., k].astype(np.int32) for k in range(3))
    return (r >= 60) & (b * 100 <= 35 * r) & (g * 100 >= 20 * r) & (g * 100 <= 75 * r)


def pixel_box(mask):
    import numpy as np
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        return None
    # pixel i covers [i, i + 1): the box of the pixels' area
    return (float(xs.min()), float(ys.min()), float(xs.max() + 1), float(ys.max() + 1))


# ---- the store's mesh and pose ---------------------------------------------------------------

def read_glb_script(path, key):
    with open(path, encoding="ascii") as f:
        text = f.read()
    m = re.fullmatch(r'\(window\.JT_GLB = window\.JT_GLB \|\| \{\}\)\["%s"\] = '
                     r'"([A-Za-z0-9+/=]*)";\s*' % re.escape(key), text)
    if m is None:
        fatal("%s: not the script setting window.JT_GLB[\"%s\"] that report_html.c writes"
              % (path, key))
    return read_glb(base64.b64decode(m.group(1)), path)


def read_glb(glb, path):
    """A GLB's JSON and its binary chunk."""
    magic, version, length = struct.unpack_from("<4sII", glb, 0)
    if magic != b"glTF" or version != 2 or length != len(glb):
        fatal("%s: not a GLB 2.0 (magic %r, version %d, length %d of %d)"
              % (path, magic, version, length, len(glb)))
    pos, doc, binary = 12, None, b""
    while pos < len(glb):
        n, kind = struct.unpack_from("<I4s", glb, pos)
        if kind == b"JSON":
            doc = json.loads(glb[pos + 8:pos + 8 + n])
        elif kind == b"BIN\x00":
            binary = glb[pos + 8:pos + 8 + n]
        pos += 8 + n
    return doc, binary


def accessor(doc, binary, index):
    import numpy as np
    a = doc["accessors"][index]
    view = doc["bufferViews"][a["bufferView"]]
    kinds = {5126: np.float32, 5125: np.uint32, 5123: np.uint16, 5121: np.uint8}
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
    dt = np.dtype(kinds[a["componentType"]])
    size = dt.itemsize * width
    stride = view.get("byteStride", size)
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    if stride == size:  # tightly packed, as jettison writes them
        arr = np.frombuffer(binary, dtype=dt, count=a["count"] * width, offset=start)
        arr = arr.reshape(a["count"], width)
    else:
        arr = np.array([np.frombuffer(binary, dtype=dt, count=width, offset=start + k * stride)
                        for k in range(a["count"])])
    return arr if width > 1 else arr[:, 0]


def part_vertices(doc, binary):
    """{node name: its mesh's POSITION values} of every node with a mesh."""
    out = {}
    for n in doc["nodes"]:
        if "mesh" in n:
            prims = doc["meshes"][n["mesh"]]["primitives"]
            out[n.get("name", "?")] = [accessor(doc, binary, p["attributes"]["POSITION"])
                                       for p in prims]
    return out


def quat_matrix(x, y, z, w):
    import numpy as np
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def node_matrix(node, rotation=None, translation=None):
    import numpy as np
    m = np.eye(4)
    if "matrix" in node:
        return np.array(node["matrix"], dtype=float).reshape(4, 4).T  # column-major
    t = translation if translation is not None else node.get("translation", [0, 0, 0])
    q = rotation if rotation is not None else node.get("rotation", [0, 0, 0, 1])
    s = node.get("scale", [1, 1, 1])
    m[:3, :3] = quat_matrix(*q) @ np.diag(s)
    m[:3, 3] = t
    return m


class StoreMesh:
    """The store node of the state's GLB: its meshes' vertices in the store node's frame, the
    static transform above it, its first keyframe."""

    def __init__(self, path):
        import numpy as np
        doc, binary = read_glb_script(path, "store")
        nodes = doc["nodes"]
        idx = [k for k, n in enumerate(nodes) if n.get("name") == "store"]
        if len(idx) != 1:
            fatal("%s: %d nodes named store (expected one)" % (path, len(idx)))
        self.node = nodes[idx[0]]
        parent = {c: k for k, n in enumerate(nodes) for c in n.get("children", [])}
        self.above = np.eye(4)  # the static nodes above the store (none in jettison's files)
        k = parent.get(idx[0])
        while k is not None:
            self.above = node_matrix(nodes[k]) @ self.above
            k = parent.get(k)
        pts = []

        def walk(k, m):
            n = nodes[k]
            if "mesh" in n:
                for prim in doc["meshes"][n["mesh"]]["primitives"]:
                    if prim.get("mode", 4) != 4:
                        continue
                    p = accessor(doc, binary, prim["attributes"]["POSITION"]).astype(float)
                    if "indices" in prim:
                        p = p[np.unique(accessor(doc, binary, prim["indices"]))]
                    pts.append(p @ m[:3, :3].T + m[:3, 3])
            for c in n.get("children", []):
                walk(c, m @ node_matrix(nodes[c]))

        walk(idx[0], np.eye(4))  # in the store node's own frame
        if not pts:
            fatal("%s: the store node has no triangles" % path)
        self.vertices = np.concatenate(pts)


M = ((0, -1, 0), (0, 0, -1), (1, 0, 0))  # helicopter axes -> glTF's (docs/gltf.md)


def to_gltf(v):
    return [sum(M[i][j] * v[j] for j in range(3)) for i in range(3)]


def store_origin(sample):
    """The store's mesh origin (the node's translation) at a sample, helicopter axes."""
    import numpy as np
    r = quat_matrix(sample["rel_q_x"], sample["rel_q_y"], sample["rel_q_z"], sample["rel_q_w"])
    cg = np.array([sample["rel_x_heli_m"], sample["rel_y_heli_m"], sample["rel_z_heli_m"]])
    return cg - r @ np.array(CG_STORE)


def store_world(mesh, sample):
    """The store's vertices in the scene (glTF axes) at an exported sample: its c.g. rel_* (the
    helicopter's axes), its attitude rel_q (heli from store); the node's translation is its mesh
    origin r_cg - R cg_store, its rotation (w, M v)."""
    v = to_gltf([sample["rel_q_x"], sample["rel_q_y"], sample["rel_q_z"]])
    m = mesh.above @ node_matrix(mesh.node, rotation=[v[0], v[1], v[2], sample["rel_q_w"]],
                                 translation=to_gltf(store_origin(sample)))
    return mesh.vertices @ m[:3, :3].T + m[:3, 3]


def look_at(eye, target):
    import numpy as np
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.array([x, y, z]), eye


def project(points, eye, target, fov_deg, width, height):
    """Pixels (x right, y down, the canvas' 0..width, 0..height) of a perspective camera at eye
    looking at target, up +Y, vertical field fov_deg, aspect width / height (three.js's)."""
    import numpy as np
    rot, eye = look_at(eye, target)
    c = (points - eye) @ rot.T
    f = 1.0 / math.tan(math.radians(fov_deg) / 2)
    if np.any(c[:, 2] >= -0.05):
        fatal("the test's camera has the store behind its near plane")
    ndc_x = f / (width / height) * c[:, 0] / -c[:, 2]
    ndc_y = f * c[:, 1] / -c[:, 2]
    return np.stack([(ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height], axis=1)


def box_of(p):
    return (float(p[:, 0].min()), float(p[:, 1].min()), float(p[:, 0].max()),
            float(p[:, 1].max()))


def choose_camera(worlds, width, height):
    """A camera from the right (helicopter +y: glTF -X), a little forward and above, at the
    distance where the store's track at the chosen times fills about 80 % of the frame."""
    import numpy as np
    allp = np.concatenate(worlds)
    target = (allp.min(axis=0) + allp.max(axis=0)) / 2
    el, az = math.radians(15), math.radians(25)
    direction = np.array([-math.cos(el) * math.cos(az), math.sin(el), math.cos(el) * math.sin(az)])
    dist = 6.0
    for _ in range(30):
        b = box_of(project(allp, target + dist * direction, target, FOV_DEG, width, height))
        fill = max((b[2] - b[0]) / width, (b[3] - b[1]) / height)
        if abs(fill - 0.8) < 0.01:
            break
        dist *= fill / 0.8
    return [float(x) for x in target + dist * direction], [float(x) for x in target]


def read_export(exe, run, scratch, series, state):
    out = os.path.join(scratch, "export-%s-%d.csv" % (series, state))
    jettison(exe, "export", run, "--series", series, "--state", str(state), "--format", "csv",
             "-o", out)
    with open(out, newline="", encoding="utf-8") as f:
        rows = [{k: (float(v) if k not in ("series",) else v) for k, v in r.items()}
                for r in csv.DictReader(f)]
    if not rows:
        fatal("jettison export gave no samples for %s state %d" % (series, state))
    return rows


def check_pose(d, exe, run, report, scratch, name, series, state, row):
    import numpy as np
    samples = read_export(exe, run, scratch, series, state)
    mesh = StoreMesh(os.path.join(report, "states", name, "store.js"))
    # the file's static pose (its first keyframe) is the export's first sample through the axes
    s0 = samples[0]
    t0 = to_gltf(store_origin(s0))
    q0 = to_gltf([s0["rel_q_x"], s0["rel_q_y"], s0["rel_q_z"]]) + [s0["rel_q_w"]]
    node_t = mesh.node.get("translation", [0, 0, 0])
    node_q = mesh.node.get("rotation", [0, 0, 0, 1])
    check("pose: the store node's first keyframe is the export's t = 0 through (X, Y, Z) = "
          "(-y, -z, x), the mesh origin r_cg - R cg_store",
          max(abs(a - b) for a, b in zip(node_t, t0)) < 1e-5 and
          min(max(abs(a - b) for a, b in zip(node_q, q0)),
              max(abs(a + b) for a, b in zip(node_q, q0))) < 1e-5,
          "node %s %s, export %s %s" % (node_t, node_q, t0, q0))
    # three stored times: the release, just before the contact, once the store has gone
    t_end = samples[-1]["t_s"]
    t_c = number(row.get("t_first_contact_s"))
    picks = [0.0, 0.9 * t_c if t_c else 0.3 * t_end,
             min(t_end, 1.5 * t_c) if t_c else 0.6 * t_end]
    chosen = []
    for t in picks:
        s = min(samples, key=lambda r: abs(r["t_s"] - t))
        if s not in chosen:
            chosen.append(s)
    worlds = [store_world(mesh, s) for s in chosen]
    width, height = d.execute_script(
        "var c = document.getElementById('view3d'); return [c.width, c.height]")
    eye, target = choose_camera(worlds, width, height)
    d.execute_script("jtViewer.showHelicopter(false); jtViewer.setCamera(arguments[0], "
                     "arguments[1], arguments[2]);", eye, target, FOV_DEG)
    log("pose check: camera at %s looking at %s, %.0f deg, %dx%d"
        % (["%.3f" % x for x in eye], ["%.3f" % x for x in target], FOV_DEG, width, height))
    boxes = []
    for s, world in zip(chosen, worlds):
        d.execute_script("jtViewer.setTime(arguments[0]);", s["t_s"])
        shown = d.execute_script("return jtViewer.time")
        img = canvas_image(d)
        mask = store_mask(img)
        got = pixel_box(mask)
        want = box_of(project(world, eye, target, FOV_DEG, width, height))
        if got is None:
            check("pose at t = %.3f s: the store's pixels are there" % s["t_s"], False,
                  "no orange pixel in the canvas")
            continue
        diff = [g - w for g, w in zip(got, want)]
        boxes.append(got)
        log("t = %.3f s (viewer %.3f s): store pixels %d, box %s, projected %s, differences "
            "(left, top, right, bottom) %s px" % (s["t_s"], shown, int(mask.sum()),
                                                  ["%.1f" % v for v in got],
                                                  ["%.1f" % v for v in want],
                                                  ["%+.2f" % v for v in diff]))
        check("pose at t = %.3f s: the store's orange pixels cover the box of its projected "
              "vertices to %.0f px (worst %.2f px)" % (s["t_s"], POSE_TOL_PX,
                                                       max(abs(v) for v in diff)),
              max(abs(v) for v in diff) <= POSE_TOL_PX and abs(shown - s["t_s"]) < 1e-6,
              "pixels %s, vertices %s (x0, y0, x1, y1), viewer's time %s"
              % (["%.1f" % v for v in got], ["%.1f" % v for v in want], shown))
    if len(boxes) == len(chosen) and len(boxes) > 1:
        moved = max(max(abs(a - b) for a, b in zip(boxes[0], bx)) for bx in boxes[1:])
        check("pose: the store moved on the canvas between the times (%.0f px)" % moved,
              moved > 10 * POSE_TOL_PX)
    # the helicopter hidden: nothing grey left (the helicopter's parts are greys and muted tones)
    img = canvas_image(d)
    px = img[..., :3].astype(np.int32)
    grey = ((np.abs(px - np.array(CLEAR)).max(axis=2) > 24) &
            (px.max(axis=2) - px.min(axis=2) < 40)).sum()
    check("pose: showHelicopter(false) hides the helicopter (%d grey pixels left)" % grey,
          grey < 0.001 * img.shape[0] * img.shape[1])
    # the end of the flight: the last sample, not the release
    last = samples[-1]
    d.execute_script("jtViewer.setTime(jtViewer.duration);")
    got = d.execute_script("return jtViewer.storePosition()")
    want = to_gltf(store_origin(last))
    err = max(abs(a - b) for a, b in zip(got, want))
    check("pose: setTime(duration) puts the store at the last sample (t = %.3f s)" % last["t_s"],
          err < 1e-4, "the store's node at %s, the last sample's at %s (off by %.3f m)"
          % (["%.3f" % v for v in got], ["%.3f" % v for v in want], err))
    return len(chosen)


# ---- the pages -------------------------------------------------------------------------------

def check_webgl(d):
    """WebGL in this headless Chromium (WEBGL_FLAGS), before any page waits for it."""
    gl = d.execute_script("""
      var g = document.createElement('canvas').getContext('webgl');
      if (!g) return null;
      var x = g.getExtension('WEBGL_debug_renderer_info');
      return g.getParameter(g.VERSION) + ', ' +
             (x ? g.getParameter(x.UNMASKED_RENDERER_WEBGL) : g.getParameter(g.RENDERER));""")
    if not check("headless Chromium has WebGL (%s)" % gl, gl is not None,
                 "no WebGL context with the flags %s" % " ".join(WEBGL_FLAGS)):
        fatal("no WebGL: the 3D views cannot be checked")


def wait_viewer(d, page, t0):
    while time.time() - t0 < 30:
        s = d.execute_script("var v = window.jtViewer; return v ? [v.ready, v.error] : null")
        if s is not None and (s[0] is True or s[1]):
            break
        time.sleep(0.05)
    else:
        s = None
    ok = s is not None and s[0] is True
    check("%s: the 3D view is ready (window.jtViewer.ready, %.1f s)" % (page, time.time() - t0),
          ok, "jtViewer %s" % ("absent or never ready" if s is None else "error: %s" % s[1]))
    return ok


def check_not_blank(d, page):
    import numpy as np
    img = canvas_image(d)
    diff = np.abs(img[..., :3].astype(np.int32) - np.array(CLEAR)).max(axis=2) > 8
    frac = diff.mean()
    h, w = img.shape[:2]
    check("%s: the 3D view is not blank (%.1f %% of %dx%d pixels differ from #eef1f4)"
          % (page, 100 * frac, w, h), frac > 0.02 and store_mask(img).sum() > 50,
          "%d pixels differ, %d store pixels" % (diff.sum(), store_mask(img).sum()))


def screenshot_state(d, shots, row):
    """The state page's 3D view just after the first contact (the contact marker shown), seen
    from the right, behind and a little below the store's mount, for the README."""
    t_c = number(row.get("t_first_contact_s"))
    d.execute_script("""
      jtViewer.setTime(0);
      var p = jtViewer.storePosition();
      jtViewer.setCamera([p[0] - 6.55, p[1] + 0.74, p[2] + 5.51],
                         [p[0] + 0.25, p[1] - 0.16, p[2] + 0.41], 35);
      jtViewer.setTime(arguments[0]);
      document.getElementById('view').scrollIntoView(true);""",
                     t_c + 0.01 if t_c is not None else 0.3)
    time.sleep(0.2)
    path = os.path.join(shots, "report-state.png")
    d.save_screenshot(path)
    log("wrote " + path)


def check_helicopters(exe, run, report, scratch, pages, links):
    """A page's helicopter (assets/helicopter-<k>.js, shared by the pages of a clearance case
    without a flapping rotor, else the page's own <name>/helicopter.js) against the state's own
    (jettison view: its main rotor flapped for that state), for the last page in the table's
    order (the first of a clearance case is the state a shared helicopter was written for)."""
    import numpy as np
    asset = {}
    for p in glob.glob(os.path.join(report, "states", "*.html")):
        with open(p, encoding="utf-8") as f:
            m = re.search(r'src="((?:\.\./assets/helicopter-\d+|[^"/]+/helicopter)\.js)"',
                          f.read())
        if m:
            path = os.path.normpath(os.path.join(os.path.dirname(p), m.group(1)))
            asset[os.path.relpath(p, report)] = os.path.relpath(path, report)
    shared = sorted([r for r in pages if r["href"] in asset], key=links.index)[-1:]
    rotors = []
    for r in shared:
        series, state = r["key"]
        out = os.path.join(scratch, "view-%s-%d.glb" % (series, state))
        jettison(exe, "view", run, "--series", series, "--state", str(state), "-o", out)
        with open(out, "rb") as f:
            own = part_vertices(*read_glb(f.read(), out))
        page = part_vertices(*read_glb_script(os.path.join(report, asset[r["href"]]),
                                              "helicopter"))
        differ = {}
        for name, prims in page.items():
            mine = own.get(name)
            if mine is None or len(mine) != len(prims) or any(a.shape != b.shape
                                                               for a, b in zip(mine, prims)):
                differ[name] = float("inf")
            else:
                e = max(float(np.abs(a - b).max()) for a, b in zip(mine, prims))
                if e > 1e-6:
                    differ[name] = e
        rotor = {k: v for k, v in differ.items() if "rotor" in k.lower()}
        rest = {k: v for k, v in differ.items() if k not in rotor}
        label = "%s (%s)" % (r["href"], asset[r["href"]])
        check("%s: the helicopter's parts are the state's own (jettison view), %d parts"
              % (label, len(page)), not rest and set(page) <= set(own),
              "parts that differ (m): %s; parts not in jettison view's file: %s"
              % (rest, sorted(set(page) - set(own))))
        rotors += ["%s: %s off by %s m" % (r["href"], k, "%.3f" % v) for k, v in rotor.items()]
    check("a page's 3D view shows its own state's rotor discs (%d checked)" % len(shared),
          shared and not rotors, "; ".join(rotors) or "no page with a helicopter")


def js_pages(links, pick):
    """The state pages opened with scripts on: the collision of the pose check, then the first
    page of each other (series, verdict)."""
    chosen, kinds = [pick], {(pick["key"][0], pick["verdict"])}
    for r in links:
        if (r["key"][0], r["verdict"]) not in kinds:
            kinds.add((r["key"][0], r["verdict"]))
            chosen.append(r)
    return chosen


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("jettison")
    ap.add_argument("scratch")
    ap.add_argument("--run", help="report this run folder (into SCRATCH/report) instead of "
                                  "making the example's")
    ap.add_argument("--states", help="jettison report's --states (default: three states of "
                                     "three kinds, see pick_states)")
    ap.add_argument("--screenshots", metavar="DIR",
                    help="save DIR/report-front.png and DIR/report-state.png")
    args = ap.parse_args()
    prerequisites()
    exe = os.path.abspath(args.jettison)
    scratch = os.path.abspath(args.scratch)
    run = make_run(exe, scratch, args.run)  # as given: the report shows it
    SUMMARIES.update(read_summaries(run))
    states = args.states or pick_states(SUMMARIES)
    report = make_report(exe, run, scratch, args.run is not None, states)
    log("report of %s (--states %s) in %s" % (run, states, report))
    if args.screenshots:
        os.makedirs(args.screenshots, exist_ok=True)
    warnings = {}

    # -- the front page, scripts on
    d = browser()
    try:
        index = os.path.join(report, "index.html")
        open_page(d, index)
        check_webgl(d)
        check_page(d, "front page", warnings, want_images=1)
        rows = check_table(d, SUMMARIES, "front page")
        if rows is None:
            fatal("no table: nothing more to check")
        check_d_pass_values(rows)
        links = [r for r in rows if r["href"]]
        pages = sorted(glob.glob(os.path.join(report, "states", "*.html")))
        check("front page: a link per state page (%d links, %d pages)" % (len(links), len(pages)),
              sorted(os.path.normpath(os.path.join(report, r["href"])) for r in links) ==
              [os.path.normpath(p) for p in pages])
        if args.screenshots:
            path = os.path.join(args.screenshots, "report-front.png")
            d.save_screenshot(path)
            log("wrote " + path)
        check_sorting(d, rows)
        check_no_figure_last(d, rows)
        check_page(d, "front page after sorting", warnings, want_images=1)

        # -- state pages with their 3D view: the collision of the pose check, and the others
        collisions = [r for r in links if r["verdict"] == "collision" and r["key"][0] == SERIES]
        if not check("front page: a collision state of series %s has a page" % SERIES,
                     bool(collisions)):
            fatal("no collision page to check")
        pick = next((r for r in collisions
                     if os.path.basename(r["href"]) == PREFERRED + ".html"), collisions[0])
        for r in js_pages(links, pick):
            label = r["href"]
            t0 = time.time()
            open_page(d, os.path.join(report, r["href"]))
            ready = wait_viewer(d, label, t0)
            check_page(d, label, warnings, want_images=2)
            if ready:
                check_not_blank(d, label)
            if r is pick and ready:
                if args.screenshots:
                    screenshot_state(d, args.screenshots, SUMMARIES[r["key"]])
                name = os.path.basename(r["href"])[:-len(".html")]
                n = check_pose(d, exe, run, report, scratch, name, r["key"][0], r["key"][1],
                               SUMMARIES[r["key"]])
                check_page(d, label + " after the pose check (%d times)" % n, warnings,
                           want_images=2)
    finally:
        d.quit()
    check_helicopters(exe, run, report, scratch, js_pages(links, pick), links)

    # -- scripts off: the table is all there, and every state page's links and images
    d = browser(scripts=False)
    try:
        open_page(d, os.path.join(report, "index.html"))
        ran = d.execute_script("var f = document.getElementById('filters');"
                               "return f ? f.children.length : -1")
        check("scripts off: the report's script did not run (no filters made)", ran == 0,
              "#filters has %s children" % ran)
        rows_off = check_table(d, SUMMARIES, "scripts off")
        check_page(d, "scripts off: front page", warnings, want_images=1)
        if rows_off is not None:
            check("scripts off: the table's rows in the report's order, as with scripts",
                  [r["key"] for r in rows_off] == [r["key"] for r in rows])
        for p in pages:
            label = "scripts off: " + os.path.relpath(p, report)
            open_page(d, p)
            res = check_page(d, label, warnings, want_images=2)
            check(label + ": its 3D view's canvas and scripts are there",
                  d.execute_script("return !!document.getElementById('view3d')") and
                  any(r["tag"] == "script" and r["attr"].endswith("/store.js") for r in res))
    finally:
        d.quit()

    for msg, n in sorted(warnings.items()):
        print("note: console warning (%dx): %s" % (n, msg))
    log("done")
    if failures:
        print("\n%d check(s) failed:" % len(failures))
        for f in failures:
            print("  - " + f)
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
