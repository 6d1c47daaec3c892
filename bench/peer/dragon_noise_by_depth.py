#!/usr/bin/env python3
"""Where the covered dragon's noise and cost are, by path vertex and light
(not a test; results in docs/walk-speed.md, "Where the snow's variance and
cost are").

snowfx renders scenes/dragon.json at one spp with two seeds for each
render/max_depth in DEPTHS, once with both lights and once with the sky's
radiance 0 (the sun alone). A path's vertices up to depth d draw the same
numbers whatever max_depth is, so for one seed the image at max_depth d
less the image at d - 1 is exactly the light that vertex d adds, and the
full image less the sun-alone image is the sky's part. (A constant sky
beside the sun has light-selection weight 0, so making it black changes no
sampling decision; only BSDF sampling and the exit splits see it.)

Components (vertex 0: the camera ray's hit, its facet lobe and glints;
vertex 1: the exit of the walk entered there, its light sample and the exit
lobe's ray; later: everything after):
  first hit   = I(max_depth=1)
  first exit  = I(2) - I(1)
  second      = I(3) - I(2)
  later       = I(full) - I(3)
each split into sun and sky. The noise of a component in a region is the
standard deviation of (A - B)/sqrt 2 over its pixels (A, B the two seeds),
relative to the region's mean of the whole image, as in
dragon_equal_noise.py (whose regions this uses). Cost: the renders' rays
(walk steps counted) and CPU seconds at each max_depth.

  python3 bench/peer/dragon_noise_by_depth.py --out out/depth [--spp 64] [-D PATH=VALUE]
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dragon_equal_noise as den  # noqa: E402

DEPTHS = (1, 2, 3)


def noise(a, b, sel, mean):
    n = len(sel)
    d = [(a[i] - b[i]) / math.sqrt(2) for i in sel]
    dm = sum(d) / n
    return math.sqrt(sum((x - dm) ** 2 for x in d) / (n - 1)) / mean


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--snowfx", default=os.path.join(den.ROOT, "build", "bin", "snowfx"))
    ap.add_argument("--out", default=os.path.join(den.ROOT, "out", "noise_by_depth"))
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=180)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--seeds", type=int, nargs=2, default=[11, 12])
    ap.add_argument("--reuse", action="store_true", help="analyse OUT's images, render nothing")
    ap.add_argument("-D", dest="defines", action="append", default=[], metavar="PATH=VALUE")
    a = ap.parse_args()
    with open(den.SCENE) as f:
        scene = json.load(f)
    full = int(scene["render"].get("max_depth", 8))
    sky = next((k for k, l in enumerate(scene["lights"]) if l["type"] == "sky"), None)
    if sky is None:
        den.die("%s: no sky light to split off" % den.SCENE)
    os.makedirs(a.out, exist_ok=True)
    tmp = os.path.join(a.out, "tmp")
    base = ["-D", "render/width=%d" % a.width, "-D", "render/height=%d" % a.height]
    for d in a.defines:
        base += ["-D", d]
    img, meta = {}, {}
    for depth in DEPTHS + (full,):
        for light in ("all", "sun"):
            extra = ["-D", "render/max_depth=%d" % depth]
            if light == "sun":
                extra += ["-D", "lights/%d/radiance=[0,0,0]" % sky]
            for s in a.seeds:
                stem = os.path.join(a.out, "d%d_%s_%d" % (depth, light, s))
                if not a.reuse:
                    den.run([a.snowfx, "render", den.SCENE, "--spp", str(a.spp), "--seed", str(s), "--threads",
                             "2", "--progress", "none"] + base + extra + ["-o", stem + "_####.exr"], stem + ".log")
                exr = stem + "_0001.exr"
                img[(depth, light, s)] = den.luminance(exr, tmp)[2]
                meta[(depth, light, s)] = (den.exr_meta(exr, "snowfx:rays"),
                                           den.exr_meta(exr, "snowfx:render_cpu_seconds"))
    s0, s1 = a.seeds
    w, h, reg = den.regions(os.path.join(a.out, "d%d_all_%d_0001.exr" % (full, s0)),
                            os.path.join(a.out, "d%d_all_%d_0001.exr" % (full, s1)), scene, tmp)
    levels = DEPTHS + (full,)
    names = ["first hit", "first exit", "second vertex", "later vertices"]

    def comp(k, light, s):
        """Component k's image for seed s: light 'sun', 'sky' or 'all'."""
        def at(depth, lt):
            return img[(depth, lt, s)] if depth > 0 else None
        def part(depth):
            if light == "all":
                return img[(depth, "all", s)]
            if light == "sun":
                return img[(depth, "sun", s)]
            return [x - y for x, y in zip(img[(depth, "all", s)], img[(depth, "sun", s)])]
        hi = part(levels[k])
        if k == 0:
            return hi
        lo = part(levels[k - 1])
        return [x - y for x, y in zip(hi, lo)]

    print("\n%dx%d, %d spp, seeds %s: noise of one image relative to the region's mean "
          "(mean of the component in brackets, luminance)" % (w, h, a.spp, a.seeds))
    print("| component | " + " | ".join(den.REGIONS) + " |")
    print("|---|" + "---|" * len(den.REGIONS))
    whole = {}
    for name in den.REGIONS:
        sel = reg[name]
        A, B = img[(full, "all", s0)], img[(full, "all", s1)]
        whole[name] = sum(A[i] + B[i] for i in sel) / (2 * len(sel))
    print("| whole image | " + " | ".join("%.4f (%.3f)" % (noise(img[(full, "all", s0)], img[(full, "all", s1)],
                                                                 reg[n], whole[n]), whole[n]) for n in den.REGIONS) + " |")
    for k, cname in enumerate(names):
        for light in ("all", "sun", "sky"):
            A, B = comp(k, light, s0), comp(k, light, s1)
            cells = []
            for n in den.REGIONS:
                sel = reg[n]
                m = sum(A[i] + B[i] for i in sel) / (2 * len(sel))
                cells.append("%.4f (%.3f)" % (noise(A, B, sel, whole[n]), m))
            print("| %s, %s | %s |" % (cname, light, " | ".join(cells)))
    print("\nCost by max_depth (both lights, mean of the seeds): rays (walk steps counted), render CPU s")
    print("| max_depth | rays | CPU s | rays added | CPU s added |")
    print("|---|---|---|---|---|")
    prev = (0.0, 0.0)
    for depth in levels:
        r = sum(meta[(depth, "all", s)][0] for s in a.seeds) / 2
        c = sum(meta[(depth, "all", s)][1] for s in a.seeds) / 2
        print("| %d | %.2f M | %.2f | %.2f M | %.2f |" % (depth, r / 1e6, c, (r - prev[0]) / 1e6, c - prev[1]))
        prev = (r, c)


if __name__ == "__main__":
    main()
