"""Cycles half of bench/peer/dragon_equal_noise.py (run inside Blender 3.4).

scenes/dragon.json rebuilt in Blender from its JSON (the same dragon scan
and transform, ground, camera, sun, sky and diffuse colours), plus snowfx's own
generated snow mesh (`snowfx generate --export`), so both renderers render
the same snow geometry, with our add-on's Cycles material for the scene's
snow preset (python/snowfx_blender/material.py: Cycles' subsurface random
walk (fixed radius) set to the same extinction, single-scattering albedo and
g, under a Fresnel-weighted GGX facet lobe; docs/python.md).

Cycles on the CPU, 2 threads, no denoising, no adaptive sampling, persistent
data; a 1-sample warm-up render first (scene sync and BVH; printed as
CYCLES_WARMUP). For each SPP and
SEED it writes OUT_DIR/cycles_sSPP_SEED.exr (linear, 32-bit) and prints
  CYCLES_RENDER seed=S spp=N seconds=T
(T: the wall time of that render call). Then, untimed, the top SPP again per
SEED with Cycles' light passes (diffuse, glossy, transmission, each direct
and indirect; subsurface goes to the diffuse ones) and light groups (the sun,
the sky) as OUT_DIR/cycles_passes_sSPP_SEED.exr (multilayer): the light-path
decomposition of noise_components.py (branch walk38-wip; with
SNOWFX_CYCLES_PASSES_ONLY=1 in the environment: those alone). Cycles' light
passes are the light without the surface's colour: DiffDir × DiffCol is the
image's share.

The pixel filter: Cycles' Gaussian of width w has σ = w/4 px (film.cpp:
exp(-2 (6x / 3w)²) over |x| < 1.5 w), so width 2 is snowfx's σ = 0.5 px.

  blender -b --factory-startup -noaudio --python-exit-code 1 --python bench/peer/cycles_dragon.py -- \\
      SNOW.ply OUT_DIR WIDTH HEIGHT SPP[,SPP...] SEED [SEED...]"""
import array
import importlib
import json
import math
import os
import struct
import sys
import time
import types

import bpy
from mathutils import Matrix, Vector

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENE = os.path.join(ROOT, "scenes", "dragon.json")
Y_UP_TO_Z_UP = Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))  # snowfx -> Blender


def read_ply(path):
    """(flat positions, flat triangle indices) of a PLY of triangles: ASCII (the
    Stanford scans) or binary little-endian with float vertex properties
    (snowfx's export). Blender's Python has no numpy here."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii", "replace").split("\n")
    nv = nf = 0
    nprops = 0
    for ln in header:
        w = ln.split()
        if w[:2] == ["element", "vertex"]:
            nv = int(w[2])
        elif w[:2] == ["element", "face"]:
            nf = int(w[2])
        elif w[:1] == ["property"] and w[1] != "list" and nf == 0:
            if w[1] != "float":
                sys.exit("cycles_dragon: %s: vertex property %s is %s, expected float" % (path, w[2], w[1]))
            nprops += 1
    if "binary_little_endian" in header[1]:
        v = array.array("f")
        v.frombytes(data[end:end + 4 * nprops * nv])
        if sys.byteorder != "little":
            v.byteswap()
        faces = struct.iter_unpack("<B3I", data[end + 4 * nprops * nv:end + 4 * nprops * nv + 13 * nf])
        tri = array.array("i", (i for f in faces for i in f[1:]))
    elif "ascii" in header[1]:
        tok = data[end:].split()
        v = array.array("f", map(float, tok[:nprops * nv]))
        ft = tok[nprops * nv:nprops * nv + 4 * nf]
        tri = array.array("i", (int(ft[k]) for k in range(4 * nf) if k % 4))
    else:
        sys.exit("cycles_dragon: %s: expected an ASCII or binary little-endian PLY" % path)
    pos = array.array("f", (v[k] for k in range(nprops * nv) if k % nprops < 3))
    return pos, tri


def mesh_object(name, pos, tri):
    me = bpy.data.meshes.new(name)
    nt = len(tri) // 3
    me.vertices.add(len(pos) // 3)
    me.vertices.foreach_set("co", pos)
    me.loops.add(3 * nt)
    me.loops.foreach_set("vertex_index", tri)
    me.polygons.add(nt)
    me.polygons.foreach_set("loop_start", array.array("i", range(0, 3 * nt, 3)))
    me.polygons.foreach_set("loop_total", array.array("i", [3]) * nt)
    me.polygons.foreach_set("use_smooth", array.array("b", [1]) * nt)  # interpolated normals, as snowfx
    me.update(calc_edges=True)
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def diffuse(name, rgb):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    tree = mat.node_tree
    for n in list(tree.nodes):
        tree.nodes.remove(n)
    bsdf = tree.nodes.new("ShaderNodeBsdfDiffuse")
    bsdf.inputs["Color"].default_value = tuple(rgb) + (1.0,)
    tree.links.new(bsdf.outputs["BSDF"], tree.nodes.new("ShaderNodeOutputMaterial").inputs["Surface"])
    return mat


def to_blender(v):
    return Vector((v[0], -v[2], v[1]))


def build(desc, width, height):
    """The scene's objects (a plane and meshes with diffuse materials), camera,
    sun and constant sky, without its generators."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    mats = desc["materials"]
    base = os.path.dirname(SCENE)
    for o in desc["objects"]:
        if o["type"] == "plane":
            hw, hd = o["width"] / 2, o["depth"] / 2  # y = 0, normal +y in snowfx
            obj = mesh_object(o["name"], array.array("f", [-hw, -hd, 0, hw, -hd, 0, hw, hd, 0, -hw, hd, 0]),
                              array.array("i", [0, 1, 2, 0, 2, 3]))
        elif o["type"] == "mesh":
            obj = mesh_object(o["name"], *read_ply(os.path.join(base, o["file"])))
            t = o.get("transform", {})
            obj.matrix_world = (Y_UP_TO_Z_UP @ Matrix.Translation(Vector(t.get("translate", (0, 0, 0)))) @
                                Matrix.Diagonal(Vector((*t.get("scale", (1, 1, 1)), 1))))
        else:
            sys.exit("cycles_dragon: object %s: type %s not handled" % (o["name"], o["type"]))
        obj.data.materials.append(diffuse(o["material"], mats[o["material"]]["color"]))

    c = desc["camera"]
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(cam)
    cam.location = to_blender(c["position"])
    cam.rotation_euler = (to_blender(c["look_at"]) - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam.data.sensor_fit = "VERTICAL"
    cam.data.angle_y = math.radians(c["fov"])
    scene.camera = cam

    sun_d = next(l for l in desc["lights"] if l["type"] == "sun")
    el, az = math.radians(sun_d["elevation"]), math.radians(sun_d["azimuth"])
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = sun_d["irradiance"]  # W/m^2 on a surface facing it
    sun.data.color = sun_d["color"]
    sun.data.angle = math.radians(sun_d["angular_diameter"])
    to_sun = to_blender((math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)))
    sun.rotation_euler = to_sun.to_track_quat("Z", "Y").to_euler()  # a sun shines along its -Z
    scene.collection.objects.link(sun)
    sky = next(l for l in desc["lights"] if l["type"] == "sky")
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = tuple(sky["radiance"]) + (1.0,)
    scene.world = world

    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"


def snow_material(desc):
    """The add-on's Cycles material for the scene's snow (python/snowfx_blender/
    material.py, its mapping in docs/python.md), loaded from the source tree
    without the add-on's plugin binding."""
    pkg = types.ModuleType("snowfx_blender")
    pkg.__path__ = [os.path.join(ROOT, "python", "snowfx_blender")]
    sys.modules["snowfx_blender"] = pkg
    material = importlib.import_module("snowfx_blender.material")
    gen = desc["generators"][0]
    m = desc["materials"][gen["material"]]
    if m.get("type") != "snow" or m.get("mode", "preset") != "preset":
        sys.exit("cycles_dragon: material %s: expected a snow preset" % gen["material"])
    return material.snow_material("snow", preset=m.get("preset", "fresh"), specular=m.get("specular", 1.0),
                                  roughness=m.get("roughness", 0.45), impurity=m.get("impurity", 0.0),
                                  impurity_type=m.get("impurity_type", "soot"))


def import_snow(path, desc):
    """snowfx's exported snow (world space, Y up) as a Blender object."""
    snow = mesh_object("snow", *read_ply(path))
    snow.matrix_world = Y_UP_TO_Z_UP
    snow.data.materials.append(snow_material(desc))
    return snow


def render(scene, spp, seed, path, tag="CYCLES_RENDER"):
    scene.cycles.samples = spp
    scene.cycles.seed = seed
    t0 = time.perf_counter()
    bpy.ops.render.render(write_still=False)
    dt = time.perf_counter() - t0
    if path:
        scene.render.image_settings.file_format = "OPEN_EXR"
        scene.render.image_settings.color_depth = "32"
        bpy.data.images["Render Result"].save_render(path, scene=scene)
    print("%s seed=%d spp=%d seconds=%.3f" % (tag, seed, spp, dt), flush=True)


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(args) < 6:
        sys.exit("usage: ... -- SNOW.ply OUT_DIR WIDTH HEIGHT SPP[,SPP...] SEED [SEED...]")
    snow_ply, out_dir = args[0], os.path.abspath(args[1])
    width, height = int(args[2]), int(args[3])
    ladder = [int(s) for s in args[4].split(",")]
    seeds = [int(s) for s in args[5:]]
    if not os.path.exists(snow_ply):
        sys.exit("cycles_dragon: no snow mesh %s" % snow_ply)
    with open(SCENE) as f:
        desc = json.load(f)
    build(desc, width, height)
    import_snow(snow_ply, desc)
    scene = bpy.context.scene
    c = scene.cycles
    c.use_denoising = False
    c.use_adaptive_sampling = False
    # snowfx's max_depth for every kind of bounce; no clamping (snowfx clamps nothing).
    depth = desc["render"].get("max_depth", 8)
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = depth
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.caustics_reflective = c.caustics_refractive = True
    c.pixel_filter_type = "GAUSSIAN"  # snowfx's default pixel filter: σ = 0.5 px (radius 1.5 px = 3σ)
    c.filter_width = 2.0  # Cycles' σ = width / 4 (the docstring)
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 2
    scene.render.use_persistent_data = True  # the warm-up below then holds the sync and BVH
    render(scene, 1, seeds[0], None, "CYCLES_WARMUP")
    for spp in ([] if os.environ.get("SNOWFX_CYCLES_PASSES_ONLY") else ladder):
        for s in seeds:
            render(scene, spp, s, os.path.join(out_dir, "cycles_s%d_%d.exr" % (spp, s)))
    # The light passes and light groups (untimed: passes cost time). A fresh
    # sync: with persistent data the passes came out black and both seeds'
    # images identical.
    scene.render.use_persistent_data = False
    layer = scene.view_layers[0]
    for kind in ("diffuse", "glossy", "transmission"):
        for part in ("direct", "indirect", "color"):
            setattr(layer, "use_pass_%s_%s" % (kind, part), True)
    for name in ("sun", "sky"):
        layer.lightgroups.add(name=name)
    bpy.data.objects["sun"].lightgroup = "sun"
    scene.world.lightgroup = "sky"
    scene.render.image_settings.file_format = "OPEN_EXR_MULTILAYER"
    scene.render.image_settings.color_depth = "32"
    for s in seeds:
        render(scene, ladder[-1], s, None, "CYCLES_PASSES")
        bpy.data.images["Render Result"].save_render(
            os.path.join(out_dir, "cycles_passes_s%d_%d.exr" % (ladder[-1], s)), scene=scene)


main()
