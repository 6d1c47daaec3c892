#!/usr/bin/env python3
"""Time to equal noise on the covered dragon (scenes/dragon.json): snowfx
against Blender 3.4's Cycles on the same geometry (not a test; method and
results in docs/peer-comparison.md).

1. `snowfx generate --export` writes the scene's snow mesh; Cycles renders
   it (bench/peer/cycles_dragon.py) with its subsurface random walk set to
   the `fresh` preset's coefficients, so both render the same snow.
2. Each renderer renders the scene at every SPP of the ladder with two
   seeds, 2 threads, the same resolution.
3. Regions come from snowfx's AOVs (object_id, normal, depth -> world
   height) and its blurred luminance (light or shadow), eroded by one pixel:
   lit snow on the dragon, shaded snow on the dragon, open (lit) ground
   snow, bare bronze. OUT/regions.png shows them.
4. Noise of one image in a region: the standard deviation over its pixels of
   (A - B) / sqrt(2), A and B the two seeds' luminance, relative to the
   region's mean. Fitted as k / sqrt(spp) over the ladder; the free log-log
   slope is printed over the ladder and between consecutive rungs.
5. Time per sample: the slope of a line fitted to each renderer's own render
   wall time against spp (snowfx: the EXR's render_seconds; Cycles: the
   render call's wall time, scene sync excluded by a warm-up render).
6. Time to a relative noise e: t = (s/sample) * (k / e)^2. The ratio
   Cycles / snowfx does not depend on e (> 1: snowfx is faster). The last
   column takes k from the top rung alone (the samplers' asymptotic rate:
   quasi-Monte Carlo can beat 1/sqrt(spp) at low spp).

From the README's set-up (scripts/install-deps.sh, scripts/fetch-assets.sh,
scripts/build.sh), alone on the machine:
  python3 bench/peer/dragon_equal_noise.py [--out out/peer_noise]
Options: --snowfx (build/bin/snowfx), --width/--height (320x180: the run fits a ~3 min benchmark slot),
--spp 4,16,64, --seeds 11 12, --reuse (analyse an earlier run's images and
times in OUT, render nothing), --reuse-cycles (render snowfx only),
-D PATH=VALUE (an override for snowfx's renders only), --target (the relative noise of the time columns, 0.01)."""
import argparse
import array
import json
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENE = os.path.join(ROOT, "scenes", "dragon.json")
REGIONS = ("lit dragon snow", "shaded dragon snow", "open ground snow", "bare bronze")


def die(msg):
    sys.exit("dragon_equal_noise: " + msg)


def run(cmd, log):
    print("+ " + " ".join(cmd), flush=True)
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        die("failed (%d), see %s: %s" % (r.returncode, log, " ".join(cmd)))
    with open(log) as f:
        return f.read()


def exr_channels(exr, chans, tmp):
    """Three channels of an EXR as three float lists, rows top first (through
    oiiotool --dumpdata: Debian's OIIO has no float format simpler to parse,
    and no Python image library is needed)."""
    part = tmp + ".exr"
    r = subprocess.run(["oiiotool", exr, "--ch", ",".join(chans), "-o", part], capture_output=True, text=True)
    if r.returncode != 0:
        die("%s: cannot read channels %s (%s)" % (exr, ",".join(chans), r.stderr.strip()))
    info = subprocess.run(["oiiotool", "--info", "-v", part], capture_output=True, text=True).stdout
    cl = re.search(r"channel list: (.*)", info)
    stored = [c.strip() for c in cl.group(1).split(",")] if cl else []
    if sorted(stored) != sorted(chans):
        die("%s: channels %s, expected %s" % (exr, stored, list(chans)))
    order = [stored.index(c) for c in chans]  # EXR stores channels sorted by name
    dump = subprocess.run(["oiiotool", "--dumpdata", part], capture_output=True, text=True).stdout
    os.remove(part)
    m = re.search(r"(\d+) x\s+(\d+)", dump)
    if not m:
        die("%s: unreadable" % exr)
    w, h = int(m.group(1)), int(m.group(2))
    out = [array.array("f", bytes(4 * w * h)) for _ in chans]
    for line in dump.splitlines():
        if line.startswith("    Pixel ("):
            xy, vals = line[11:].split("):")
            x, y = xy.split(",")
            i = int(y) * w + int(x)
            v = vals.split()
            for c, k in enumerate(order):
                out[c][i] = float(v[k])
    return w, h, out


def luminance(exr, tmp):
    w, h, (r, g, b) = exr_channels(exr, ("R", "G", "B"), tmp)
    return w, h, [0.2126 * r[i] + 0.7152 * g[i] + 0.0722 * b[i] for i in range(w * h)]


def exr_meta(exr, key):
    r = subprocess.run(["oiiotool", "--info", "-v", exr], capture_output=True, text=True)
    m = re.search(r"%s: \"?([0-9.eE+-]+)" % re.escape(key), r.stdout)
    if not m:
        die("%s: no %s in its metadata" % (exr, key))
    return float(m.group(1))


def camera_rays(scene, w, h):
    """Per-pixel unit ray directions of the scene's pinhole camera (camera.cpp)."""
    cam = scene["camera"]
    eye, at = cam["position"], cam["look_at"]
    up = cam.get("up", [0.0, 1.0, 0.0])
    norm = lambda v: [c / math.sqrt(sum(x * x for x in v)) for c in v]
    cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    fwd = norm([at[i] - eye[i] for i in range(3)])
    right = norm(cross(fwd, up))
    upv = cross(right, fwd)
    hy = math.tan(math.radians(cam["fov"]) / 2)
    hx = hy * w / h
    dirs = []
    for y in range(h):
        sy = hy - 2 * hy * (y + 0.5) / h
        for x in range(w):
            sx = -hx + 2 * hx * (x + 0.5) / w
            dirs.append(norm([fwd[i] + sx * right[i] + sy * upv[i] for i in range(3)]))
    return eye, dirs


def box_blur(img, w, h, r):
    """(2r+1)^2 box mean, clamped at the borders."""
    def blur_rows(src, w, h):
        out = array.array("f", bytes(4 * w * h))
        for y in range(h):
            row = src[y * w:(y + 1) * w]
            for x in range(w):
                lo, hi = max(0, x - r), min(w, x + r + 1)
                out[y * w + x] = sum(row[lo:hi]) / (hi - lo)
        return out
    def transpose(src, w, h):
        out = array.array("f", bytes(4 * w * h))
        for y in range(h):
            out[y::h] = src[y * w:(y + 1) * w]
        return out
    return transpose(blur_rows(transpose(blur_rows(img, w, h), w, h), h, w), h, w)


def regions(exr_a, exr_b, scene, tmp):
    """Region name -> list of pixel indices, from snowfx's AOVs at the ladder's
    top. Light and shadow are told apart on the two seeds' mean luminance blurred
    over 5x5 pixels, so a pixel's own noise hardly decides whether it is kept
    (selecting on the noisy value would bias the noise it measures)."""
    w, h, (nx, ny, nz) = exr_channels(exr_a, ("normal.X", "normal.Y", "normal.Z"), tmp)
    _, _, (oid, depth, _) = exr_channels(exr_a, ("object_id.id", "depth.Z", "normal.Y"), tmp)
    la, lb = luminance(exr_a, tmp)[2], luminance(exr_b, tmp)[2]
    lum = box_blur(array.array("f", (0.5 * (x + y) for x, y in zip(la, lb))), w, h, 2)
    ids = {o["name"]: k + 1 for k, o in enumerate(scene["objects"])}  # objects 1..N, generators after
    snow_id = len(scene["objects"]) + 1
    sun = next(l for l in scene["lights"] if l["type"] == "sun")
    el, az = math.radians(sun["elevation"]), math.radians(sun["azimuth"])
    to_sun = (math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az))
    eye, dirs = camera_rays(scene, w, h)
    cand = {name: [] for name in REGIONS}
    for i in range(w * h):
        if not math.isfinite(depth[i]):
            continue
        height = eye[1] + depth[i] * dirs[i][1]
        lit_facing = nx[i] * to_sun[0] + ny[i] * to_sun[1] + nz[i] * to_sun[2] > 0.2
        o = round(oid[i])
        if o == snow_id and height > 0.15:  # the dragon's snow (the ground cover is ~4 cm)
            cand["lit dragon snow" if lit_facing else "shaded dragon snow"].append(i)
        elif o == snow_id and height < 0.08 and ny[i] > 0.97:
            cand["open ground snow"].append(i)
        elif o == ids["dragon"]:
            cand["bare bronze"].append(i)
    # Light, not only orientation: lit pixels brighter than half the lit median
    # (cast shadows move to "shaded"); open ground snow lit only.
    lit = cand["lit dragon snow"]
    med = sorted(lum[i] for i in lit)[len(lit) // 2] if lit else 0.0
    cand["shaded dragon snow"] += [i for i in lit if lum[i] <= 0.5 * med]
    cand["lit dragon snow"] = [i for i in lit if lum[i] > 0.5 * med]
    gr = cand["open ground snow"]
    gmed = sorted(lum[i] for i in gr)[len(gr) // 2] if gr else 0.0
    cand["open ground snow"] = [i for i in gr if lum[i] > 0.5 * gmed]
    out = {}
    for name, sel in cand.items():
        s = set(sel)
        # Erode by one pixel: edges differ between renderers (filters, geometry).
        out[name] = [i for i in sel if 0 < i % w < w - 1 and all((i + d) in s for d in (-1, 1, -w, w))]
        if len(out[name]) < 16:
            die("region %s: %d pixels (expected >= 16): has the scene changed?" % (name, len(out[name])))
    return w, h, out


def write_region_map(reg, w, h, png, tmp):
    """The regions as colours (to look at): lit snow yellow, shaded snow blue,
    ground snow green, bronze red."""
    colours = dict(zip(REGIONS, ((255, 220, 0), (40, 90, 255), (0, 200, 60), (220, 40, 40))))
    px = bytearray(3 * w * h)
    for name, sel in reg.items():
        for i in sel:
            px[3 * i:3 * i + 3] = bytes(colours[name])
    with open(tmp + ".ppm", "wb") as f:
        f.write(b"P6\n%d %d\n255\n" % (w, h) + bytes(px))
    subprocess.run(["oiiotool", tmp + ".ppm", "-o", png], check=True)
    os.remove(tmp + ".ppm")


def region_noise(a, b, sel):
    """(mean, relative noise of one image) from two seeds' luminance."""
    n = len(sel)
    mean = sum(a[i] + b[i] for i in sel) / (2 * n)
    d = [(a[i] - b[i]) / math.sqrt(2) for i in sel]
    dm = sum(d) / n
    sd = math.sqrt(sum((x - dm) ** 2 for x in d) / (n - 1))
    return mean, sd / mean


def fit_line(xs, ys):
    """Least-squares (intercept, slope)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return my - slope * mx, slope


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--snowfx", default=os.path.join(ROOT, "build", "bin", "snowfx"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "peer_noise"))
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=180)
    ap.add_argument("--spp", default="4,16,64")
    ap.add_argument("--seeds", type=int, nargs=2, default=[11, 12])
    ap.add_argument("--target", type=float, default=0.01)
    ap.add_argument("--reuse", action="store_true", help="analyse an earlier run's images in OUT, render nothing")
    ap.add_argument("--reuse-cycles", action="store_true", help="render snowfx only, reuse OUT's Cycles images")
    ap.add_argument("-D", dest="defines", action="append", default=[], metavar="PATH=VALUE",
                    help="scene override for snowfx's renders only (e.g. materials/snow/sparkle=0)")
    a = ap.parse_args()
    ladder = [int(s) for s in a.spp.split(",")]
    if len(ladder) < 2:
        die("--spp: expected at least two sample counts, got %s" % a.spp)
    for tool in ("blender", "oiiotool"):
        if subprocess.run(["sh", "-c", "command -v " + tool], capture_output=True).returncode != 0:
            die("%s not found (scripts/install-deps.sh)" % tool)
    for f in (a.snowfx, SCENE, os.path.join(ROOT, "assets", "stanford-dragon", "dragon_vrip.ply")):
        if not os.path.exists(f):
            die("missing %s (scripts/build.sh, scripts/fetch-assets.sh)" % f)
    os.makedirs(a.out, exist_ok=True)
    tmp = os.path.join(a.out, "tmp")
    with open(SCENE) as f:
        scene = json.load(f)
    size = ["-D", "render/width=%d" % a.width, "-D", "render/height=%d" % a.height]
    for d in a.defines:
        size += ["-D", d]

    # The snow both renderers render (the generator cache makes the renders below skip it).
    snow = os.path.join(a.out, "snow.ply")
    t0 = time.perf_counter()
    if not a.reuse:
        run([a.snowfx, "generate", SCENE, "--export", snow], os.path.join(a.out, "generate.log"))
        print("snow mesh exported in %.1f s" % (time.perf_counter() - t0))

    sx = {}
    for spp in ladder:
        for s in a.seeds:
            stem = os.path.join(a.out, "snowfx_s%d_%d" % (spp, s))
            if not a.reuse:
                run([a.snowfx, "render", SCENE, "--spp", str(spp), "--seed", str(s), "--threads", "2",
                     "--progress", "none"] + size + ["-o", stem + "_####.exr"], stem + ".log")
            exr = stem + "_0001.exr"
            sx[(spp, s)] = (exr, exr_meta(exr, "snowfx:render_seconds"))

    clog = os.path.join(a.out, "cycles.log")
    if not a.reuse and not a.reuse_cycles:
        run(["blender", "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
             os.path.join(ROOT, "bench", "peer", "cycles_dragon.py"), "--", snow, a.out,
             str(a.width), str(a.height), ",".join(map(str, ladder))] + [str(s) for s in a.seeds], clog)
    with open(clog) as f:
        cy = {(int(n), int(s)): (os.path.join(a.out, "cycles_s%s_%s.exr" % (n, s)), float(t))
              for s, n, t in re.findall(r"CYCLES_RENDER seed=(\d+) spp=(\d+) seconds=([0-9.]+)", f.read())}
    missing = [k for k in sx if k not in cy or not os.path.exists(cy[k][0])]
    if missing:
        die("%s: no Cycles render for (spp, seed) %s" % (clog, missing))

    w, h, reg = regions(sx[(ladder[-1], a.seeds[0])][0], sx[(ladder[-1], a.seeds[1])][0], scene, tmp)
    write_region_map(reg, w, h, os.path.join(a.out, "regions.png"), tmp)
    lum = {}
    for who, runs in (("snowfx", sx), ("cycles", cy)):
        for key, (exr, _) in runs.items():
            lw, lh, lum[(who, key)] = luminance(exr, tmp)
            if (lw, lh) != (w, h):
                die("%s: %dx%d, expected %dx%d" % (exr, lw, lh, w, h))

    per_sample = {}
    print("\n%dx%d, seeds %s, 2 threads. Render wall time (s) against spp:" % (w, h, a.seeds))
    for who, runs in (("snowfx", sx), ("cycles", cy)):
        xs = [spp for spp, _ in sorted(runs) if spp in ladder]
        ts = [runs[k][1] for k in sorted(runs) if k[0] in ladder]
        c0, c1 = fit_line(xs, ts)
        per_sample[who] = c1
        print("  %-6s %s -> %.3f s + %.4f s/sample" % (who, " ".join("%d:%.2f" % p for p in zip(xs, ts)), c0, c1))

    print("\nRelative noise of one image per region (std of (A - B)/sqrt 2 over its pixels / mean):")
    print("| region | pixels | renderer | mean | " + " | ".join("%d spp" % n for n in ladder) +
          " | slope | slope per rung | k |")
    print("|---|---|---|---|" + "---|" * len(ladder) + "---|---|---|")
    k = {}
    for name in REGIONS:
        sel = reg[name]
        for who in ("snowfx", "cycles"):
            res = [region_noise(lum[(who, (n, a.seeds[0]))], lum[(who, (n, a.seeds[1]))], sel) for n in ladder]
            mean = res[-1][0]
            logs = [math.log(r[1]) for r in res]
            _, slope = fit_line([math.log(n) for n in ladder], logs)
            # Between consecutive rungs: a free fit over the ladder is pulled by
            # its lowest rung (Cycles' 4-spp images are noisier than its rate
            # above 16 spp predicts), these show where the rate differs.
            rungs = " / ".join("%.2f" % ((logs[j + 1] - logs[j]) / math.log(ladder[j + 1] / ladder[j]))
                               for j in range(len(ladder) - 1))
            # k / sqrt(spp) with the exponent held at -1/2 (the Monte Carlo rate).
            k[(name, who)] = math.exp(sum(l + 0.5 * math.log(n) for l, n in zip(logs, ladder)) / len(ladder))
            k[(name, who, "top")] = res[-1][1] * math.sqrt(ladder[-1])  # the top rung alone
            print("| %s | %d | %s | %.4f | %s | %.2f | %s | %.3f |" % (name, len(sel), who, mean,
                  " | ".join("%.4f" % r[1] for r in res), slope, rungs, k[(name, who)]))

    print("\nTime to %.3g %% relative noise (s/sample x (k / e)^2; ratio = Cycles / snowfx):" % (100 * a.target))
    print("| region | snowfx s | Cycles s | ratio | ratio from %d spp alone |" % ladder[-1])
    print("|---|---|---|---|---|")
    for name in REGIONS:
        ts, tc = ((per_sample[who] * (k[(name, who)] / a.target) ** 2) for who in ("snowfx", "cycles"))
        top = (per_sample["cycles"] * k[(name, "cycles", "top")] ** 2) / (per_sample["snowfx"] * k[(name, "snowfx", "top")] ** 2)
        print("| %s | %.1f | %.1f | %.2f | %.2f |" % (name, ts, tc, tc / ts, top))


if __name__ == "__main__":
    main()
