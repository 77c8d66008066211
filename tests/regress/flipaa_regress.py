"""Shared code of flipaa's speed-against-error harness.

Renders scenes of povray-scenes/manifest with a given povray binary, keeps
cached references, computes error with OpenImageIO and cost from POV-Ray's
own statistics.  Used by corpus-report, showcase and the make-check gates.
"""

import hashlib
import json
import math
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile


def ensure_oiio():
    """Import OpenImageIO; if this interpreter lacks it (e.g. a pyenv or venv
    python3 comes first on PATH), re-execute the script with Debian's."""
    try:
        import OpenImageIO  # noqa: F401
        return
    except ImportError:
        pass
    system_py = "/usr/bin/python3"
    if (os.path.realpath(sys.executable) != os.path.realpath(system_py)
            and os.path.exists(system_py)
            and not os.environ.get("FLIPAA_REEXEC")):
        os.environ["FLIPAA_REEXEC"] = "1"
        os.execv(system_py, [system_py] + sys.argv)
    sys.stderr.write("error: python module OpenImageIO not found "
                     "(Debian package python3-openimageio)\n")
    sys.exit(99)


ensure_oiio()
import OpenImageIO as oiio  # noqa: E402
from OpenImageIO import ImageBufAlgo  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOP_SRCDIR = os.path.abspath(os.path.join(HERE, "..", ".."))
SCENES_DIR = os.path.join(TOP_SRCDIR, "povray-scenes")
MANIFEST = os.path.join(SCENES_DIR, "manifest")
EXAMPLES_DIR = os.environ.get("POVRAY_EXAMPLES", "/usr/share/povray-3.7/scenes")
INCLUDE_DIR = os.environ.get("POVRAY_INCLUDE", "/usr/share/povray-3.7/include")
POVRAY_STOCK = os.environ.get("POVRAY_STOCK") or "/usr/bin/povray"

# Settings of every render (after the scene's own manifest options):
# fixed clock/frame, no display, no pause, no stray ini (see run_povray).
COMMON_ARGS = ["-D", "-P", "+K0"]
# The reference: every pixel supersampled on an 8x8 grid + centre, no jitter.
REF_ARGS = ["+A0.0", "+AM1", "+R8", "-J"]
# Convergence check of the reference.
CONV_ARGS = ["+A0.0", "+AM1", "+R6", "-J"]
# Bump when the way references are made changes (invalidates the cache).
REF_FORMAT = "1"


def default_povray():
    """env POVRAY_PATCHED if that binary exists, else POVRAY_STOCK."""
    p = os.environ.get("POVRAY_PATCHED")
    return p if p and os.path.exists(p) else POVRAY_STOCK


def cache_dir():
    base = os.environ.get("FLIPAA_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "flipaa", "refs")
    os.makedirs(base, exist_ok=True)
    return base


def log(msg):
    sys.stderr.write(msg + "\n")
    sys.stderr.flush()


# ---------------------------------------------------------------- manifest

class Scene:
    def __init__(self, name, path, options, tags):
        self.name = name
        self.path = path
        self.options = options
        self.tags = tags

    def __repr__(self):
        return "Scene(%s)" % self.name


def expand(text):
    return (text.replace("{examples}", EXAMPLES_DIR)
                .replace("{scenes}", SCENES_DIR)
                .replace("{include}", INCLUDE_DIR))


def read_manifest(path=MANIFEST):
    """Parse the manifest (format in povray-scenes/README)."""
    scenes = []
    seen = set()
    with open(path, encoding="utf-8") as f:
        for lineno, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            cols = line.split("\t")
            if len(cols) != 4:
                raise ValueError("%s:%d: expected 4 tab-separated columns, got %d"
                                 % (path, lineno, len(cols)))
            name, scene, opts, tags = (c.strip() for c in cols)
            if name in seen:
                raise ValueError("%s:%d: duplicate scene name %s" % (path, lineno, name))
            seen.add(name)
            scene = expand(scene)
            if not os.path.isabs(scene):
                scene = os.path.join(os.path.dirname(os.path.abspath(path)), scene)
            options = [] if opts == "-" else [expand(o) for o in shlex.split(opts)]
            taglist = [] if tags == "-" else [t for t in tags.split(",") if t]
            scenes.append(Scene(name, scene, options, taglist))
    return scenes


def select_scenes(scenes, names=None, tags=None, exclude_tags=None):
    out = []
    for s in scenes:
        if names and s.name not in names:
            continue
        if tags and not (set(tags) & set(s.tags)):
            continue
        if exclude_tags and (set(exclude_tags) & set(s.tags)):
            continue
        out.append(s)
    if names:
        missing = set(names) - {s.name for s in out}
        if missing:
            raise ValueError("unknown scene(s): %s" % ", ".join(sorted(missing)))
    return out


# ---------------------------------------------------------------- povray

_INCLUDE_RE = re.compile(r'#\s*include\s+"([^"]+)"')


def scene_files(scene):
    """The scene file and every file it #includes by a literal name that can
    be found in its search path (scene dir, +L dirs, standard includes)."""
    search = [os.path.dirname(scene.path)]
    search += [o[2:] for o in scene.options if o[:2] in ("+L", "-L")]
    search.append(INCLUDE_DIR)
    found, todo = [], [scene.path]
    while todo:
        p = todo.pop()
        if p in found:
            continue
        found.append(p)
        try:
            with open(p, "rb") as f:
                text = f.read().decode("latin-1")
        except OSError:
            continue
        for inc in _INCLUDE_RE.findall(text):
            for d in [os.path.dirname(p)] + search:
                cand = os.path.join(d, inc)
                if os.path.isfile(cand):
                    todo.append(os.path.abspath(cand))
                    break
    return found


_version_cache = {}


def povray_version(povray):
    if povray not in _version_cache:
        try:
            r = subprocess.run([povray, "--version"], capture_output=True, text=True,
                               timeout=60, env=_povray_env(tempfile.gettempdir()))
        except OSError as e:
            raise RuntimeError("cannot run %s: %s" % (povray, e))
        lines = [l for l in (r.stdout + r.stderr).splitlines()
                 if "configuration file" not in l and l.strip()]
        _version_cache[povray] = "\n".join(lines)
    return _version_cache[povray]


def _povray_env(cwd):
    env = dict(os.environ)
    ini = os.path.join(cwd, "flipaa-empty.ini")
    if not os.path.exists(ini):
        with open(ini, "w") as f:
            f.write("; empty: keeps povray from reading a stray povray.ini\n")
    env["POVINI"] = ini
    env.pop("DISPLAY", None)
    return env


_TIME_RE = re.compile(r"^\s*(\w[\w ]*?) Time:\s+(\d+) hours\s+(\d+) minutes\s+(\d+) seconds"
                      r"\s+\(([\d.]+) seconds\)\s*\n\s*using (\d+) thread\(s\) with ([\d.]+)"
                      r" CPU-seconds total", re.M)
_PIX_RE = re.compile(r"^Pixels:\s+(\d+)\s+Samples:\s+(\d+)\s+Smpls/Pxl:\s+([\d.]+)", re.M)
_METHOD_RE = re.compile(r"Antialiasing\.+On\s+\(Method (\d+)")
_AAOFF_RE = re.compile(r"Antialiasing\.+Off")
# statistics the +AM4 patch adds (patches/0004)
_AM4_RE = re.compile(r"Adaptive AA \(Method 4\): preset (\S+), threshold \((\w+)\) ([\d.]+|-)")
_AM4_PIXELS_RE = re.compile(r"^AA Pixels:\s+(\d+)\s+Refined:\s+(\d+) \(([\d.]+)%\)"
                            r"\s+Escalated:\s+(\d+) \(([\d.]+)%\)", re.M)
_AM4_RAYS_RE = re.compile(r"^Primary:\s+(\d+)\s+Extra:\s+(\d+)\s*$", re.M)
_AM4_PERPIXEL_RE = re.compile(r"^Rays/Pxl:\s+([\d.]+) \(primary ([\d.]+), extra ([\d.]+)\)", re.M)
# valgrind --tool=cachegrind's summaries, one per process it followed; the
# first line valgrind writes names the process it started
_VALGRIND_PID_RE = re.compile(r"^==(\d+)== ", re.M)
_IREFS_RE = re.compile(r"^==(\d+)== I\s+refs:\s+([\d,]+)", re.M)


def parse_stats(text):
    """Parse POV-Ray 3.7's end-of-render statistics (stderr).

    Returns pixels, samples, the method POV-Ray reports using, and per phase
    (Parse, Trace, ...) the wall seconds and CPU seconds, where printed."""
    st = {"pixels": None, "samples": None, "method": None, "times": {}}
    m = _PIX_RE.search(text)
    if m:
        st["pixels"] = int(m.group(1))
        st["samples"] = int(m.group(2))
    m = _METHOD_RE.search(text)
    if m:
        st["method"] = int(m.group(1))
    elif _AAOFF_RE.search(text):
        st["method"] = -1
    m = _AM4_RE.search(text)
    if m:
        st["am4_preset"] = m.group(1)
        st["am4_threshold_mode"] = m.group(2)
        st["am4_threshold"] = None if m.group(3) == "-" else float(m.group(3))
    m = _AM4_PIXELS_RE.search(text)
    if m:
        st["am4_pixels"], st["am4_refined"] = int(m.group(1)), int(m.group(2))
        st["am4_refined_share"] = float(m.group(3)) / 100.0
        st["am4_escalated"] = int(m.group(4))
        st["am4_escalated_share"] = float(m.group(5)) / 100.0
    m = _AM4_RAYS_RE.search(text)
    if m:
        st["am4_primary"], st["am4_extra"] = int(m.group(1)), int(m.group(2))
    m = _AM4_PERPIXEL_RE.search(text)
    if m:
        st["am4_rays_per_pixel"] = float(m.group(1))
        st["am4_primary_per_pixel"] = float(m.group(2))
        st["am4_extra_per_pixel"] = float(m.group(3))
    # the started process's count: a wrapper script (build/povray/bin/povray)
    # execs POV-Ray in its own process, and its helpers (dirname, a
    # subshell) have summaries of their own
    first = _VALGRIND_PID_RE.search(text)
    for m in _IREFS_RE.finditer(text):
        if first and m.group(1) == first.group(1):
            st["irefs"] = int(m.group(2).replace(",", ""))
    for m in _TIME_RE.finditer(text):
        st["times"][m.group(1).strip()] = {"wall": float(m.group(5)),
                                           "threads": int(m.group(6)),
                                           "cpu": float(m.group(7))}
    return st


STARTUP_TIMEOUT = "Timed out waiting for worker thread startup"


class RenderError(RuntimeError):
    pass


def run_povray(povray, scene, args, width, height, out, threads=2, depth=8, timeout=3600,
               wrapper=()):
    """Render scene to out (PNG) and return the parsed statistics.  wrapper:
    a command the render runs under (e.g. valgrind and its options)."""
    out = os.path.abspath(out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    # povray runs in a scratch directory (it reads ./povray.ini), so a
    # relative binary path given on the command line must be resolved here
    if os.sep in povray:
        povray = os.path.abspath(povray)
    with tempfile.TemporaryDirectory(prefix="flipaa-render-") as cwd:
        # later options win: the scene's manifest options may override the
        # thread count (scenes that are deterministic only single-threaded)
        cmd = list(wrapper) + [povray, "+I" + scene.path, "+L" + INCLUDE_DIR] + COMMON_ARGS
        cmd += ["+W%d" % width, "+H%d" % height, "+WT%d" % threads,
                "+FN%s" % ("16" if depth == 16 else ""), "+O" + out]
        cmd += scene.options + list(args)
        for attempt in (1, 2):
            r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True,
                               timeout=timeout, env=_povray_env(cwd))
            text = r.stdout + r.stderr
            # POV-Ray gives up starting its worker threads on a busy machine;
            # that is not a property of the scene or method: retry once
            if r.returncode == 0 or STARTUP_TIMEOUT not in text or attempt == 2:
                break
            log("  note: povray worker startup timed out (busy machine), retrying once")
        if r.returncode != 0 or not os.path.exists(out):
            tail = "\n".join(text.splitlines()[-15:])
            raise RenderError("povray failed (rc %d): %s\n%s" % (r.returncode, " ".join(cmd), tail))
    st = parse_stats(text)
    st["cmd"] = cmd
    st["log"] = text
    st["width"], st["height"] = width, height
    if st["pixels"] is not None:
        st["rays_per_pixel"] = (st["pixels"] + st["samples"]) / float(width * height)
    else:
        st["rays_per_pixel"] = None
    tr = st["times"].get("Trace")
    st["trace_cpu"] = tr["cpu"] if tr else None
    st["trace_wall"] = tr["wall"] if tr else None
    return st


# --trace-children: POV-Ray may be started by a wrapper script, which execs
# it; without the option valgrind counts the shell alone
CACHEGRIND = ["valgrind", "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null",
              "--trace-children=yes"]


def count_instructions(povray, scene, args, width, height, out):
    """Instructions POV-Ray executes to render scene with args at width x
    height, one render thread, under valgrind's cachegrind ("I refs"), less
    those of a 1x1 render with the same arguments (start-up and parse): a
    deterministic stand-in for the trace time."""
    full = run_povray(povray, scene, list(args), width, height, out, threads=1,
                      wrapper=CACHEGRIND, timeout=6 * 3600)
    tiny = run_povray(povray, scene, list(args), 1, 1, out + ".1x1.png", threads=1,
                      wrapper=CACHEGRIND)
    os.remove(out + ".1x1.png")
    if full.get("irefs") is None or tiny.get("irefs") is None:
        raise RenderError("no 'I refs' line in valgrind's output: %s" % " ".join(full["cmd"]))
    if full["irefs"] <= tiny["irefs"]:
        # the cost's logarithm is taken: a count that is not POV-Ray's
        # (valgrind not following it) must not pass as one
        raise RenderError("%d instructions at %dx%d, not more than the 1x1 render's %d: "
                          "valgrind did not count POV-Ray: %s"
                          % (full["irefs"], width, height, tiny["irefs"], " ".join(full["cmd"])))
    return full["irefs"] - tiny["irefs"]


_am4_cache = {}


def am4_supported(povray):
    """True if povray really runs +AM4.  Stock 3.7.0.10 silently clips the
    method to 2, so render a tiny frame with +AM4 and read the method POV-Ray
    reports.  FLIPAA_AM4=0/1 overrides the probe."""
    force = os.environ.get("FLIPAA_AM4")
    if force in ("0", "1"):
        return force == "1"
    if povray not in _am4_cache:
        flat = Scene("probe", os.path.join(SCENES_DIR, "own", "flat.pov"), [], [])
        with tempfile.TemporaryDirectory(prefix="flipaa-probe-") as d:
            try:
                st = run_povray(povray, flat, ["+A0.3", "+AM4"], 16, 16,
                                os.path.join(d, "probe.png"), threads=1)
                _am4_cache[povray] = (st["method"] == 4)
            except (RenderError, OSError, subprocess.SubprocessError):
                _am4_cache[povray] = False
    return _am4_cache[povray]


# ---------------------------------------------------------------- images

def read_image(path):
    buf = oiio.ImageBuf(path)
    if buf.has_error:
        raise RuntimeError("cannot read %s: %s" % (path, buf.geterror()))
    return buf


def thresholds(depth):
    """'Off by more than k/255' on integer data: half a quantum of the file
    depth above k/255, so an exact k-level difference does not count."""
    q = 0.5 / (255.0 if depth == 8 else 65535.0)
    return 2.0 / 255 + q, 8.0 / 255 + q


def compare(img_path, ref_path, depth=8):
    """Error of an image against its reference, all channels (RGB or RGBA),
    computed by OpenImageIO.  share_gt2/share_gt8: fraction of pixels whose
    largest channel error exceeds 2/255 and 8/255."""
    a, b = read_image(img_path), read_image(ref_path)
    if (a.spec().width, a.spec().height, a.spec().nchannels) != \
            (b.spec().width, b.spec().height, b.spec().nchannels):
        raise RuntimeError("image shapes differ: %s %s" % (img_path, ref_path))
    t2, t8 = thresholds(depth)
    r = ImageBufAlgo.compare(a, b, t8, t2)
    # (r.error only flags that some pixel exceeded failthresh)
    if a.has_error or b.has_error:
        raise RuntimeError("OIIO compare failed: %s %s" % (a.geterror(), b.geterror()))
    npix = float(a.spec().width * a.spec().height)
    psnr = r.PSNR if r.rms_error > 0 else math.inf
    return {"rmse": r.rms_error, "psnr": psnr, "max_error": r.maxerror,
            "mean_error": r.meanerror,
            "share_gt2": r.nwarn / npix, "share_gt8": r.nfail / npix}


def images_identical(a_path, b_path):
    """Decoded pixels equal (PNG files carry timestamps; never compare bytes)."""
    a, b = read_image(a_path), read_image(b_path)
    if (a.spec().width, a.spec().height, a.spec().nchannels) != \
            (b.spec().width, b.spec().height, b.spec().nchannels):
        return False
    r = ImageBufAlgo.compare(a, b, 0.0, 0.0)
    return r.nwarn == 0 and r.nfail == 0 and r.maxerror == 0.0


def oiiotool(*args):
    cmd = ["oiiotool"] + [str(a) for a in args]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("oiiotool failed: %s\n%s" % (" ".join(cmd), r.stderr))


ERRMAP_GAIN = 8


def error_map(img_path, ref_path, out_path, gain=ERRMAP_GAIN):
    """Grey error map: largest channel of |img - ref|, times gain."""
    oiiotool(img_path, ref_path, "--absdiff", "--maxchan", "--mulc", gain,
             "-d", "uint8", "-o", out_path)


# ---------------------------------------------------------------- contact sheets

def method_label(args):
    """Short name of a method from its POV-Ray arguments, as a user would
    type it: '-A' is +AM0, Antialias_Preset=NAME and +AT<mode> give the
    preset and mode names alone ('+AM4 +A0.3 fast')."""
    words = []
    for a in (args.split() if isinstance(args, str) else list(args)):
        if a == "-A":
            words.append("+AM0 (no AA)")
        elif a.startswith("Antialias_Preset="):
            words.append(a.split("=", 1)[1])
        elif a.startswith("+AT"):
            words.append(a[3:])
        else:
            words.append(a)
    return " ".join(words)


def cost_label(row):
    """The label lines under a method's image: method, rays/px, time ratio
    against +AM0 and PSNR, from a measured row (measure or corpus-report)."""
    return [method_label(row["args"]),
            "%s rays/px" % fmt(row.get("rays_per_pixel"), ".2f"),
            "%sx time" % fmt(row.get("cpu_ratio"), ".2f"),
            "%s dB" % fmt(row.get("psnr"), ".2f")]


def _font():
    """A TrueType font file for oiiotool --text: the DejaVu Sans matplotlib
    ships (python3-matplotlib is a dependency of the harness already), since
    OpenImageIO finds no default font on a bare system."""
    from matplotlib import font_manager
    return font_manager.findfont(font_manager.FontProperties(family="DejaVu Sans"),
                                 fallback_to_default=True)


def _tile_rgb(path, w, h, scale):
    """An image as an h x w x 3 float array: one channel made grey, alpha
    dropped, scaled up by an integer factor (nearest, pixels stay visible)
    or resized to w x h."""
    import numpy as np
    if path is None:
        return np.zeros((h, w, 3), np.float32)
    buf = read_image(path)
    spec = buf.spec()
    a = buf.get_pixels(oiio.FLOAT).reshape(spec.height, spec.width, spec.nchannels)
    a = np.repeat(a[:, :, :1], 3, axis=2) if spec.nchannels == 1 else a[:, :, :3]
    if scale > 1:
        a = np.repeat(np.repeat(a, scale, axis=0), scale, axis=1)
    if a.shape[:2] != (h, w):
        src = oiio.ImageBuf(oiio.ImageSpec(a.shape[1], a.shape[0], 3, oiio.FLOAT))
        src.set_pixels(oiio.ROI(0, a.shape[1], 0, a.shape[0], 0, 1, 0, 3), np.ascontiguousarray(a))
        dst = ImageBufAlgo.resize(src, roi=oiio.ROI(0, w, 0, h, 0, 1, 0, 3))
        a = dst.get_pixels(oiio.FLOAT).reshape(h, w, 3)
    return a


def labelled_sheet(tiles, labels, out_png, row_titles=None, title=None, tile_size=None,
                   label_after_row=0, pad=4):
    """Write a contact sheet: tiles[r][c] (image paths, None for a black
    tile), one column per method; under row label_after_row each column's
    label lines (cost_label), the row titles at the left, title lines on
    top.  Tiles are scaled to tile_size (w, h) (default: the first tile's
    size, small crops scaled up by an integer factor to at least 160 px).
    Text with oiiotool --text."""
    import numpy as np
    first = next(p for row in tiles for p in row if p is not None)
    spec = read_image(first).spec()
    scale = 1
    if tile_size is None:
        scale = max(1, -(-160 // spec.width))
        tile_size = (spec.width * scale, spec.height * scale)
    tw, th = tile_size
    font = _font()
    size = max(11, min(16, tw // 12))
    line = int(round(size * 1.3))
    ncols = max(len(r) for r in tiles)
    # wrap label lines at word boundaries to the tile width (DejaVu Sans
    # averages about 0.6 em per character)
    def wrap(lines, px):
        per_line = max(8, int(px / (0.6 * size)))
        out = []
        for t in lines:
            cur = ""
            for word in t.split(" "):
                if cur and len(cur) + 1 + len(word) > per_line:
                    out.append(cur)
                    cur = word
                else:
                    cur = (cur + " " + word) if cur else word
            out.append(cur)
        return out
    labels = [wrap(lab, tw) for lab in labels]
    nlabel = max((len(lab) for lab in labels), default=0)
    label_h = nlabel * line + pad
    left = (max(len(t) for t in row_titles) * size * 6 // 10 + 2 * pad) if row_titles else 0
    width = left + ncols * (tw + pad) + pad
    title = wrap(title, width - 2 * pad) if title else None
    top = (len(title) * line + pad) if title else 0
    heights = [th + (label_h if r == label_after_row else 0) for r in range(len(tiles))]
    height = top + sum(h + pad for h in heights) + pad
    canvas = np.zeros((height, width, 3), np.float32)
    texts = []  # (x, y baseline, text)
    for i, t in enumerate(title or []):
        texts.append((pad, top - pad - (len(title) - 1 - i) * line - line // 4, t))
    y = top + pad
    for r, row in enumerate(tiles):
        for c in range(ncols):
            x = left + pad + c * (tw + pad)
            canvas[y:y + th, x:x + tw] = _tile_rgb(row[c] if c < len(row) else None,
                                                   tw, th, scale)
            if r == label_after_row and c < len(labels):
                for k, t in enumerate(labels[c]):
                    texts.append((x + 2, y + th + (k + 1) * line - line // 4, t))
        if row_titles and r < len(row_titles):
            texts.append((pad, y + th // 2 + size // 2, row_titles[r]))
        y += heights[r] + pad
    tmp = out_png + ".tmp.png"
    buf = oiio.ImageBuf(oiio.ImageSpec(width, height, 3, oiio.FLOAT))
    buf.set_pixels(oiio.ROI(0, width, 0, height, 0, 1, 0, 3), np.clip(canvas, 0, 1))
    if not buf.write(tmp, oiio.UINT8):
        raise RuntimeError("cannot write %s: %s" % (tmp, buf.geterror()))
    cmd = [tmp]
    for x, yb, t in texts:
        # oiiotool would read a text starting with '-' as an option
        cmd += ["--text:x=%d:y=%d:font=%s:size=%d:color=1,1,1" % (x, yb, font, size),
                " " + t if t.startswith("-") else t]
    try:
        oiiotool(*(cmd + ["-d", "uint8", "-o", out_png]))
    finally:
        os.remove(tmp)


# ---------------------------------------------------------------- references

def ref_key(povray, scene, width, height, args, depth):
    h = hashlib.sha256()
    h.update(("flipaa-ref %s\n" % REF_FORMAT).encode())
    for p in scene_files(scene):
        h.update(os.path.relpath(p, os.path.dirname(scene.path)).encode() + b"\0")
        try:
            with open(p, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
        except OSError:
            h.update(b"missing")
    h.update(json.dumps([scene.options, COMMON_ARGS, list(args), width, height, depth]).encode())
    h.update(povray_version(povray).encode())
    return h.hexdigest()[:24]


def reference(povray, scene, width, height, depth=8, threads=2, convergence=True,
              refresh=False):
    """Path of the cached reference image of scene at width x height, and its
    info (rays/px, convergence PSNR of +R6 against +R8 when computed)."""
    key = ref_key(povray, scene, width, height, REF_ARGS, depth)
    d = os.path.join(cache_dir(), "%s-%dx%d-%s" % (scene.name, width, height, key))
    img = os.path.join(d, "ref.png")
    info_path = os.path.join(d, "info.json")
    info = {}
    if not refresh and os.path.exists(img) and os.path.exists(info_path):
        with open(info_path) as f:
            info = json.load(f)
    else:
        os.makedirs(d, exist_ok=True)
        log("  reference %s %dx%d (%s)" % (scene.name, width, height, " ".join(REF_ARGS)))
        st = run_povray(povray, scene, REF_ARGS, width, height, img + ".tmp.png",
                        threads=threads, depth=depth)
        os.replace(img + ".tmp.png", img)
        info = {"scene": scene.name, "width": width, "height": height,
                "args": REF_ARGS, "rays_per_pixel": st["rays_per_pixel"],
                "trace_cpu": st["trace_cpu"], "povray": povray_version(povray)}
        with open(info_path, "w") as f:
            json.dump(info, f, indent=1)
    if convergence and "conv_psnr" not in info:
        log("  convergence %s %dx%d (%s)" % (scene.name, width, height, " ".join(CONV_ARGS)))
        conv = os.path.join(d, "conv-r6.png")
        run_povray(povray, scene, CONV_ARGS, width, height, conv, threads=threads, depth=depth)
        c = compare(conv, img, depth)
        info["conv_psnr"] = c["psnr"]
        info["conv_rmse"] = c["rmse"]
        with open(info_path, "w") as f:
            json.dump(info, f, indent=1)
    return img, info


# ---------------------------------------------------------------- misc

def median(values):
    vals = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return statistics.median(vals) if vals else None


def fmt(v, spec):
    if v is None:
        return "-"
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return format(v, spec)


# ---------------------------------------------------------------- stock curve
#
# The stock-equivalent speed-up of an +AM4 setting on one scene is the cost
# stock POV-Ray's best curve needs for the +AM4 image's PSNR, over the +AM4
# cost.  Stock's curve is the upper concave hull of its settings and of +AM0
# (a stock setting too, at cost 1) in (log cost, PSNR), cut at its highest
# point: the most favourable reading for stock, as if +A could be tuned
# between its settings and as if more cost never lowered the PSNR.  Cost is
# anything per render over +AM0's of the same scene: the trace CPU time
# (ratio) or the rays per pixel.

# stock's seven settings, by their names in results.csv (corpus-report's
# METHODS give their options); the stock curve of the stock-equivalent
# speed-up is their upper concave hull.  The playback harness renders the
# same seven by these names (tests/harness/stock.cpp, flipaa-render --stock).
STOCK_SETTINGS = ["am1-default", "am1-a0.1", "am1-uniform-r3", "am2-default", "am2-a0.1",
                  "am2-uniform-r2", "am2-uniform-r3"]

# an exact image (PSNR inf) counts as this many dB, above any 8- or 16-bit
# error, so the curve stays finite
EXACT_PSNR = 100.0


def _finite_psnr(p):
    return EXACT_PSNR if math.isinf(p) else p


def stock_curve(points):
    """points: [(cost, psnr)] of the stock settings (+AM0 among them, if it is
    to be the left end).  Returns the vertices [(log cost, psnr)] of their
    upper concave hull, left to right, up to the highest PSNR."""
    pts = sorted((math.log(c), _finite_psnr(p)) for c, p in points)
    hull = []
    for x, y in pts:
        if hull and hull[-1][0] == x:      # equal cost: keep the better
            if y <= hull[-1][1]:
                continue
            hull.pop()
        # drop the last vertex while it lies on or below the chord to (x, y)
        while len(hull) >= 2 and ((hull[-1][0] - hull[-2][0]) * (y - hull[-2][1])
                                  - (hull[-1][1] - hull[-2][1]) * (x - hull[-2][0])) >= 0:
            hull.pop()
        hull.append((x, y))
    top = max(range(len(hull)), key=lambda i: hull[i][1])
    return hull[:top + 1]


def curve_cost(curve, psnr):
    """(mark, log cost) the curve needs to reach psnr: mark "" where it
    crosses psnr (linear in log cost between vertices), ">" with None where
    it never does, "<" with its left end where psnr is at or below the left
    end (the curve needs at most that cost)."""
    psnr = _finite_psnr(psnr)
    if psnr > curve[-1][1]:
        return ">", None
    if psnr <= curve[0][1]:
        return "<", curve[0][0]
    for (x0, y0), (x1, y1) in zip(curve, curve[1:]):
        if y0 < psnr <= y1:
            return "", x0 + (x1 - x0) * (psnr - y0) / (y1 - y0)
    raise AssertionError("curve not monotonic")


def curve_psnr(curve, logcost):
    """(mark, PSNR) of the curve at log cost: "" inside it (and past its
    highest point, where it stays flat), "<" left of its left end (the
    curve's cheapest PSNR, at a cost the curve cannot go down to)."""
    if logcost < curve[0][0]:
        return "<", curve[0][1]
    for (x0, y0), (x1, y1) in zip(curve, curve[1:]):
        if logcost <= x1:
            return "", y0 + (y1 - y0) * (logcost - x0) / (x1 - x0)
    return "", curve[-1][1]


def stock_equivalent(stock, cost, psnr):
    """Stock-equivalent reading of one +AM4 result (cost over +AM0's, PSNR)
    against stock's [(cost, psnr)] on the same scene.  Returns a dict:
      speedup, speedup_mark  stock's cost for psnr / cost; ">" a lower bound
                             (stock never gets there: its dearest setting's
                             cost / cost), "<" an upper bound (psnr at or
                             below the curve's left end)
      stock_cost             the cost stock needs (None with ">")
      gain_db, gain_mark     psnr minus the curve's PSNR at cost; "<" an upper
                             bound where cost is beyond stock's dearest
                             setting (more cost might buy stock more), ">" a
                             lower bound where cost is below the left end"""
    curve = stock_curve(stock)
    mark, x = curve_cost(curve, psnr)
    dearest = max(c for c, _ in stock)
    if mark == ">":
        need = None
        speedup = dearest / cost
    else:
        need = math.exp(x)
        speedup = need / cost
    lc = math.log(cost)
    gmark, at = curve_psnr(curve, lc)
    gain = _finite_psnr(psnr) - at
    if gmark == "<":
        gmark = ">"     # the curve there is at most its left end: gain at least
    elif cost > dearest:
        gmark = "<"
    return {"speedup": speedup, "speedup_mark": mark, "stock_cost": need,
            "gain_db": gain, "gain_mark": gmark}


def scene_speedups(rows, stock_ids, am4_ids, key, with_am0=True):
    """rows of one scene and size (corpus-report's results).  key: the cost
    column ("cpu_ratio" or "rays_per_pixel"), taken over +AM0's.  Returns
    {method: stock_equivalent(...)} for each +AM4 method of am4_ids with a
    row; {} where +AM0's PSNR is inf (nothing to anti-alias) or a stock
    setting is missing."""
    by = {r["method"]: r for r in rows}
    am0 = by.get("am0")
    if (am0 is None or am0.get("psnr") is None or math.isinf(am0["psnr"])
            or not am0.get(key)):
        return {}
    stock = []
    for sid in stock_ids:
        r = by.get(sid)
        if r is None or r.get(key) is None or r.get("psnr") is None:
            return {}
        stock.append((r[key] / am0[key], r["psnr"]))
    if with_am0:
        stock.append((1.0, am0["psnr"]))
    out = {}
    for mid in am4_ids:
        r = by.get(mid)
        if r is None or r.get(key) is None or r.get("psnr") is None:
            continue
        out[mid] = stock_equivalent(stock, r[key] / am0[key], r["psnr"])
    return out


def summarise_speedups(per_scene):
    """per_scene: {scene: stock_equivalent dict} of one +AM4 method.  Median
    (bounds counted at their bound), worst (scene, mark, value), the scenes
    below 1.0 [(scene, mark, value)], the median gain in dB and the worst
    (scene, mark, dB)."""
    if not per_scene:
        return None
    items = sorted(per_scene.items())
    worst = min(items, key=lambda kv: kv[1]["speedup"])
    worst_db = min(items, key=lambda kv: kv[1]["gain_db"])
    return {"scenes": len(items),
            "median": statistics.median(v["speedup"] for _, v in items),
            "worst": (worst[0], worst[1]["speedup_mark"], worst[1]["speedup"]),
            "below1": [(s, v["speedup_mark"], v["speedup"]) for s, v in items
                       if v["speedup"] < 1.0],
            "median_gain_db": statistics.median(v["gain_db"] for _, v in items),
            "worst_gain_db": (worst_db[0], worst_db[1]["gain_mark"], worst_db[1]["gain_db"])}


def fmt_mark(mark, v, spec=".2f"):
    return "-" if v is None else mark + format(v, spec)


def measure(povray, scene, width, height, methods, imgdir, ref, rounds=3, threads=2,
            depth=8, progress=True, sample_maps=False):
    """Render methods [(id, args)] of scene back to back, rounds times, with
    +AM0 first in each round; return one row per method: rays/px, median
    trace CPU and wall ratio to +AM0, error against ref, image path.  With
    sample_maps, the +AM4 methods also write imgdir/<id>.map.png in the
    first round (Antialias_Sample_Map, written after the timed trace)."""
    os.makedirs(imgdir, exist_ok=True)
    allm = [("am0", ["-A"])] + [m for m in methods if m[0] != "am0"]
    per = {mid: {"cpu": [], "wall": [], "st": None, "png": None, "stable": True}
           for mid, _ in allm}
    for rnd in range(rounds):
        base = None
        for mid, margs in allm:
            png = os.path.join(imgdir, "%s.png" % mid if rnd == 0 else "%s.round%d.png" % (mid, rnd))
            extra = (["Antialias_Sample_Map=" + os.path.join(imgdir, "%s.map.png" % mid)]
                     if sample_maps and rnd == 0 and "+AM4" in margs else [])
            st = run_povray(povray, scene, list(margs) + extra, width, height, png,
                            threads=threads, depth=depth)
            if mid == "am0":
                base = st
            p = per[mid]
            if base["trace_cpu"] and st["trace_cpu"] is not None:
                p["cpu"].append(st["trace_cpu"] / base["trace_cpu"])
            if base["trace_wall"] and st["trace_wall"] is not None:
                p["wall"].append(st["trace_wall"] / base["trace_wall"])
            if rnd == 0:
                p["st"], p["png"] = st, png
            else:
                p["stable"] = p["stable"] and images_identical(png, p["png"])
                os.remove(png)
            if progress:
                log("[round %d/%d] %s %dx%d %-14s %.2f rays/px, trace %.3f s CPU"
                    % (rnd + 1, rounds, scene.name, width, height, mid,
                       st["rays_per_pixel"] or float("nan"), st["trace_cpu"] or float("nan")))
    rows = []
    for mid, margs in allm:
        p = per[mid]
        row = {"scene": scene.name, "size": "%dx%d" % (width, height), "method": mid,
               "args": " ".join(margs), "rays_per_pixel": p["st"]["rays_per_pixel"],
               "cpu_ratio": median(p["cpu"]), "wall_ratio": median(p["wall"]),
               "stable": p["stable"], "png": p["png"], "stats": p["st"]}
        if ref:
            row.update(compare(p["png"], ref, depth))
        rows.append(row)
    return rows
