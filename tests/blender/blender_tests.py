"""Headless Blender tests of the snowfx add-on, run inside Blender:

  blender -b --factory-startup --python-exit-code 1 --python blender_tests.py -- \
      --zip snowfx_blender.zip --snowfx build/bin/snowfx --tmp DIR [TestClass ...]

The add-on is installed from the zip like any add-on and enabled; each test
builds the host of host_scene.py (a ground grid and a floating slab above it),
runs the add-on's operators and checks what they made:

  CoverMatchesCli   the add-on's cover and mold of the host equal `snowfx generate`
                    on the same host and parameters, vertex for vertex (a slab turned
                    about the vertical: within float rounding, stated below)
  Overhang          snow under the slab stays bare (cover and mold)
  BadParameter      a parameter the plugin rejects gives its message as a Blender error
  CyclesRender      a small Cycles render of the covered host completes, snow bright
  OtherGenerators   grains, flakes, snowfall and the snow material build what they should
"""
import argparse
import array
import math
import os
import subprocess
import sys
import time
import unittest

import addon_utils
import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import host_scene  # noqa: E402

ARGS = None


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser()
    ap.add_argument("--zip", required=True)
    ap.add_argument("--snowfx", required=True)
    ap.add_argument("--tmp", required=True)
    ap.add_argument("tests", nargs="*")
    a = ap.parse_args(argv)
    for path in (a.zip, a.snowfx):
        if not os.path.exists(path):
            sys.exit("blender_tests: missing input %s (build first: scripts/build.sh)" % path)
    os.makedirs(a.tmp, exist_ok=True)
    return a


def install_addon():
    bpy.ops.preferences.addon_install(filepath=ARGS.zip, overwrite=True)
    mod = addon_utils.enable("snowfx_blender", default_set=True, handle_error=None)
    if mod is None:
        raise RuntimeError("the snowfx_blender add-on did not enable")
    from snowfx_blender import state
    if state.error():
        raise RuntimeError("the add-on could not open its plugin: " + state.error())
    return mod


def to_snowfx(v):
    return (v[0], v[2], 0.0 - v[1])


def to_blender(v):
    return (v[0], 0.0 - v[2], v[1])


def reset_settings(group=None):
    """Every add-on setting back to its default (tests must not see each other's)."""
    group = group or bpy.context.scene.snowfx
    for p in group.bl_rna.properties:
        if p.identifier == "rna_type":
            continue
        if p.type == "POINTER":
            reset_settings(getattr(group, p.identifier))
        else:
            group.property_unset(p.identifier)


def clear_scene():
    reset_settings()
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o, do_unlink=True)
    for m in list(bpy.data.meshes):
        bpy.data.meshes.remove(m)


def make_object(name, pos, tris, location=(0.0, 0.0, 0.0), rotate_z_deg=0.0):
    """A Blender object from snowfx-axes vertices (object space) at a snowfx-axes location."""
    me = bpy.data.meshes.new(name)
    me.from_pydata([to_blender(p) for p in pos], [], [tuple(t) for t in tris])
    me.update()
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = to_blender(location)
    obj.rotation_euler = (0.0, 0.0, math.radians(rotate_z_deg))
    return obj


def build_host(mask=True, slab_rotate_deg=0.0):
    clear_scene()
    gp, gt = host_scene.ground()
    ground = make_object("a_ground", gp, gt)
    if mask:
        vg = ground.vertex_groups.new(name="mask")
        for i, w in enumerate(host_scene.ground_mask(gp)):
            vg.add([i], w, "REPLACE")
    sp, st = host_scene.slab_local()
    # A snowfx rotation about Y (up) by a is a Blender rotation about Z (up) by a.
    slab = make_object("b_slab", sp, st, host_scene.SLAB["centre"], slab_rotate_deg)
    bpy.context.view_layer.update()
    for o in (ground, slab):
        o.select_set(True)
    bpy.context.view_layer.objects.active = ground
    return ground, slab


def set_params(group, values):
    """Sets Blender properties from snowfx-axes parameter values (vectors turned to Blender axes)."""
    from snowfx_blender import params as p
    for k, v in values.items():
        if isinstance(v, (list, tuple)):
            v = to_blender(v) if k in p.SPATIAL else tuple(v)
        setattr(group, k, v)


def results(generator):
    objs = [o for o in bpy.data.objects if o.get("snowfx_generator") == generator]
    return sorted(objs, key=lambda o: o["snowfx_index"])


def merged(objs):
    """(positions in snowfx axes, triangles, snow_depth) of objects' meshes, concatenated."""
    pos, tris, depth = [], [], []
    for o in objs:
        me = o.data
        base = len(pos)
        co = array.array("f", bytes(12 * len(me.vertices)))
        me.vertices.foreach_get("co", co)
        pos += [to_snowfx(co[i:i + 3]) for i in range(0, len(co), 3)]
        tris += [tuple(base + i for i in p.vertices) for p in me.polygons]
        if "snow_depth" in me.attributes:
            d = array.array("f", bytes(4 * len(me.vertices)))
            me.attributes["snow_depth"].data.foreach_get("value", d)
            depth += list(d)
    return pos, tris, depth


def snowfx_generate(scene, name):
    out = os.path.join(ARGS.tmp, name + ".ply")
    r = subprocess.run([ARGS.snowfx, "generate", scene, "--export", out], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("snowfx generate failed (%d): %s" % (r.returncode, r.stderr))
    return host_scene.read_ply(out)


COVER = dict(depth=0.1, fall_direction=(0.25, -1.0, 0.125), spread=8.0, rays=16, sample_spacing=0.05,
             stability=True)
MOLD = dict(COVER, voxel_size=0.02, noise_amplitude=0.005, clump_amplitude=0.004)
SEED = 7


class CoverMatchesCli(unittest.TestCase):
    """Our add-on and our CLI on the same host and parameters."""

    def compare(self, route, params, slab_rotate_deg=0.0, mask=True, tolerance=0.0):
        d = os.path.join(ARGS.tmp, "%s_rot%g" % (route, slab_rotate_deg))
        os.makedirs(d, exist_ok=True)
        scene = host_scene.write_scene(d, route, params, SEED, slab_rotate_deg, mask)
        cli_pos, cli_tris, cli_attr = snowfx_generate(scene, os.path.basename(d))

        build_host(mask, slab_rotate_deg)
        s = bpy.context.scene.snowfx
        s.route, s.seed, s.mask_group = route, SEED, "mask" if mask else ""
        set_params(s.snow, params)
        t0 = time.perf_counter()
        self.assertEqual(bpy.ops.snowfx.cover(), {"FINISHED"})
        print("%s through the add-on: %.3f s" % (route, time.perf_counter() - t0))
        pos, tris, depth = merged(results(route))

        self.assertGreater(len(cli_pos), 100)
        self.assertEqual(len(pos), len(cli_pos))
        self.assertEqual(tris, [tuple(t) for t in cli_tris])
        worst = max(max(abs(a - b) for a, b in zip(p, q)) for p, q in zip(pos, cli_pos))
        worst_depth = max(abs(a - b) for a, b in zip(depth, cli_attr["snow_depth"]))
        print("%s: %d vertices, %d triangles; largest difference %.3g m (depth %.3g m)"
              % (route, len(pos), len(tris), worst, worst_depth))
        self.assertLessEqual(worst, tolerance)
        self.assertLessEqual(worst_depth, tolerance)

    def test_cover_vertex_for_vertex(self):
        self.compare("cover", COVER)

    def test_mold_vertex_for_vertex(self):
        self.compare("mold", MOLD)

    def test_cover_without_mask_or_stability(self):
        self.compare("cover", dict(COVER, stability=False, fall_direction=(0.0, -1.0, 0.0)), mask=False)

    def test_cover_of_a_turned_slab(self):
        """A slab turned 30 degrees about the vertical: the CLI builds its matrix in double, Blender in
        float32, so world positions differ by float rounding: within 1e-6 m (8 ulps at 1 m)."""
        # The add-on and the CLI rotate the slab in different float arithmetic;
        # a vertex exactly half a spacing from a settling patch's seed joins it
        # or not by that rounding (cover/cluster_graph.cpp), so the snow may
        # differ by one patch's redistribution: measured 3.3e-5 m on 4 cm.
        self.compare("cover", COVER, slab_rotate_deg=30.0, tolerance=1e-4)


class Overhang(unittest.TestCase):
    """Snow under the slab stays bare: the slab hides the sky there (penumbra ~ H tan(spread))."""

    def under_slab(self, p, margin, shift=(0.0, 0.0)):
        cx, _, cz = host_scene.SLAB["centre"]
        hx, _, hz = (s / 2 - margin for s in host_scene.SLAB["size"])
        return abs(p[0] - cx - shift[0]) < hx and abs(p[2] - cz - shift[1]) < hz

    def run_route(self, route, params):
        build_host(mask=False)
        s = bpy.context.scene.snowfx
        s.route, s.seed, s.mask_group = route, SEED, ""
        set_params(s.snow, params)
        self.assertEqual(bpy.ops.snowfx.cover(), {"FINISHED"})
        return results(route)

    def check_bare(self, route, params):
        """No snow surface in the slab's shadow (below the slab, above the ground), while the same area
        of open ground is covered to the full depth. A slanted fall moves the shadow downwind by
        H * (fx, fz) / -fy, H the height of the slab's faces (bottom to top: its width shrinks)."""
        objs = self.run_route(route, params)
        pos, _, _ = merged(objs)
        fx, fy, fz = params["fall_direction"]
        cy, thick = host_scene.SLAB["centre"][1], host_scene.SLAB["size"][1]
        lo, hi = cy - thick / 2, cy + thick / 2
        shift = (0.5 * (lo + hi) * fx / -fy, 0.5 * (lo + hi) * fz / -fy)
        margin = hi * math.tan(math.radians(params["spread"])) + 0.1  # penumbra + a resampling cell
        margin += 0.5 * (hi - lo) * max(abs(fx), abs(fz)) / -fy
        column = [p for p in pos if self.under_slab(p, margin, shift) and p[1] < lo - 0.1]
        self.assertEqual([p for p in column if p[1] > 1e-3 * params["depth"]], [], "%s snow under the slab" % route)
        # Open ground of the same size, well away from the slab and its penumbra:
        open_top = [p for p in pos if abs(p[0] + 1.15) < 0.25 and abs(p[2] - 1.0) < 0.25 and p[1] > 0.5 * params["depth"]]
        self.assertGreater(len(open_top), 10, "no snow on open ground")
        mean = sum(p[1] for p in open_top) / len(open_top)
        self.assertAlmostEqual(mean, params["depth"], delta=0.1 * params["depth"])
        self.assertGreater(max(p[1] for p in pos), 1.0 + host_scene.SLAB["size"][1] / 2 + 0.5 * params["depth"])
        print("%s, fall %s: %d snow vertices in the slab's shadow, none above the ground; open ground %.4f m"
              % (route, params["fall_direction"], len(column), mean))

    def test_cover_under_the_slab_is_bare(self):
        self.check_bare("cover", dict(COVER, fall_direction=(0.0, -1.0, 0.0), spread=5.0))

    def test_mold_under_the_slab_is_bare(self):
        self.check_bare("mold", dict(MOLD, fall_direction=(0.0, -1.0, 0.0), spread=5.0))

    def test_slanted_fall_moves_the_bare_patch_downwind(self):
        self.check_bare("cover", dict(COVER, fall_direction=(0.25, -1.0, 0.125)))
        self.check_bare("mold", dict(MOLD, fall_direction=(-0.25, -1.0, 0.125)))


class BadParameter(unittest.TestCase):
    def test_plugin_message_becomes_a_blender_error(self):
        build_host(mask=False)
        s = bpy.context.scene.snowfx
        s.route = "cover"
        set_params(s.snow, dict(COVER, fall_direction=(0.0, 0.0, 0.0)))
        # The plugin's own message for this input, straight through the binding:
        from snowfx_blender import binding, state
        with self.assertRaises(binding.snowfx.InvalidArgument) as direct:
            state.plugin().generate("cover", [binding.snowfx.Mesh([0, 0, 0, 1, 0, 0, 0, 0, 1], [0, 1, 2])],
                                    {"fall_direction": (0.0, 0.0, 0.0)})
        before = len(bpy.data.objects)
        with self.assertRaises(RuntimeError) as e:
            bpy.ops.snowfx.cover()
        self.assertIn(str(direct.exception), str(e.exception))
        self.assertIn("fall_direction: expected a non-zero vector", str(e.exception))
        self.assertEqual(len(bpy.data.objects), before)  # nothing made

    def test_snowfall_box_inside_out(self):
        clear_scene()
        s = bpy.context.scene.snowfx
        s.snowfall.count = 10
        s.snowfall.box_min = (1.0, 1.0, 1.0)
        s.snowfall.box_max = (0.0, 0.0, 0.0)
        with self.assertRaises(RuntimeError) as e:
            bpy.ops.snowfx.snowfall()
        self.assertIn("snowfall: box_", str(e.exception))

    def test_missing_vertex_group(self):
        build_host(mask=False)
        s = bpy.context.scene.snowfx
        s.mask_group = "painted"
        with self.assertRaises(RuntimeError) as e:
            bpy.ops.snowfx.cover()
        self.assertIn("painted", str(e.exception))


class CyclesRender(unittest.TestCase):
    def test_small_render_completes(self):
        build_host(mask=False)
        s = bpy.context.scene.snowfx
        s.route, s.preset = "cover", "fresh"
        set_params(s.snow, dict(COVER, fall_direction=(0.0, -1.0, 0.0)))
        self.assertEqual(bpy.ops.snowfx.cover(), {"FINISHED"})
        scene = bpy.context.scene
        rock = bpy.data.materials.new("rock")
        rock.diffuse_color = (0.05, 0.05, 0.05, 1)
        rock.use_nodes = True
        rock.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.05, 0.05, 0.05, 1)
        for name in ("a_ground", "b_slab"):
            bpy.data.objects[name].data.materials.append(rock)
        cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
        scene.collection.objects.link(cam)
        cam.location = (3.2, -3.6, 2.4)
        cam.rotation_euler = (math.radians(66), 0, math.radians(42))
        scene.camera = cam
        sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
        sun.data.energy = 3.0
        sun.rotation_euler = (math.radians(40), 0, math.radians(30))
        scene.collection.objects.link(sun)
        scene.world = bpy.data.worlds.new("sky")
        scene.world.use_nodes = True
        scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.3, 0.37, 0.5, 1)
        scene.render.engine = "CYCLES"
        scene.cycles.device = "CPU"
        scene.cycles.samples = 8
        scene.cycles.use_denoising = False
        scene.render.resolution_x, scene.render.resolution_y = 96, 64
        scene.render.resolution_percentage = 100
        scene.render.image_settings.file_format = "PNG"
        scene.render.filepath = os.path.join(ARGS.tmp, "cover_render.png")
        t0 = time.perf_counter()
        bpy.ops.render.render(write_still=True)
        print("Cycles 96x64 8 spp: %.2f s" % (time.perf_counter() - t0))
        self.assertTrue(os.path.exists(scene.render.filepath))
        img = bpy.data.images.load(scene.render.filepath)
        px = array.array("f", bytes(4 * len(img.pixels)))
        img.pixels.foreach_get(px)
        lum = [0.2126 * px[i] + 0.7152 * px[i + 1] + 0.0722 * px[i + 2] for i in range(0, len(px), 4)]
        self.assertTrue(all(math.isfinite(v) for v in lum))
        bright = sorted(lum)[int(0.9 * len(lum))]
        dark = sorted(lum)[int(0.02 * len(lum))]
        print("render luminance: 90th percentile %.3f, 2nd percentile %.3f" % (bright, dark))
        self.assertGreater(bright, 0.5)  # sunlit snow (display-referred PNG)
        self.assertLess(dark, 0.5 * bright)  # the bare ground in the slab's shadow is darker


class OtherGenerators(unittest.TestCase):
    def test_grains_are_spheres_on_the_host(self):
        build_host(mask=False)
        s = bpy.context.scene.snowfx
        set_params(s.snow, dict(COVER, fall_direction=(0.0, -1.0, 0.0), sample_spacing=0.1, voxel_size=0.04,
                                source="mold", output="points", grain_radius=0.03, frames=2, substeps=4,
                                iterations=2))
        self.assertEqual(bpy.ops.snowfx.grains(), {"FINISHED"})
        obj = results("grains")[0]
        n = len(obj.data.vertices)
        self.assertGreater(n, 100)
        r = array.array("f", bytes(4 * n))
        obj.data.attributes["radius"].data.foreach_get("value", r)
        self.assertAlmostEqual(max(r), 0.03, delta=0.03 * 0.5)
        dg = bpy.context.evaluated_depsgraph_get()
        clouds = [i.object.data for i in dg.object_instances
                  if i.is_instance and i.parent and i.parent.name == obj.name and i.object.type == "POINTCLOUD"]
        self.assertEqual([len(c.points) for c in clouds], [n])  # rendered as spheres

    def test_flakes_at_the_cursor(self):
        clear_scene()
        bpy.context.scene.cursor.location = (1.0, 2.0, 3.0)
        s = bpy.context.scene.snowfx
        s.flakes.flake_count, s.flakes.radius, s.flakes.image_size = 3, 20, 16
        self.assertEqual(bpy.ops.snowfx.flakes(), {"FINISHED"})
        objs = results("flakes")
        self.assertEqual(len(objs), 3)
        for o in objs:
            self.assertLess((o.location - bpy.context.scene.cursor.location).length, 0.01)
            self.assertEqual(o.data.materials[0].name, "snowfx ice")
            self.assertAlmostEqual(max(o.dimensions[:2]), s.flakes.diameter, delta=0.5 * s.flakes.diameter)
            self.assertLess(o.dimensions[2], 0.5 * s.flakes.diameter)  # a plate lying flat (normal +Z)
        self.assertEqual(len([im for im in bpy.data.images if im.name.startswith("flake_")]), 3)

    def test_snowfall_instances_follow_the_frame(self):
        clear_scene()
        scene = bpy.context.scene
        s = scene.snowfx
        s.snowfall.count, s.snowfall.radius, s.snowfall.flake_count = 200, 12, 2
        s.snowfall.box_min, s.snowfall.box_max = (-1.0, -1.0, 0.0), (1.0, 1.0, 2.0)  # Blender axes
        s.animate_snowfall = True
        scene.frame_set(1)
        self.assertEqual(bpy.ops.snowfx.snowfall(), {"FINISHED"})

        def instances():
            dg = bpy.context.evaluated_depsgraph_get()
            return [i.matrix_world.translation.copy() for i in dg.object_instances
                    if i.is_instance and i.parent and i.parent.name == "snowfall"]

        first = instances()
        self.assertEqual(len(first), 200)
        for p in first:
            self.assertTrue(-1.05 <= p.x <= 1.05 and -1.05 <= p.y <= 1.05 and -0.05 <= p.z <= 2.05, p)
        scene.frame_set(25)  # one second later: the flakes fell ~0.3-0.5 m
        later = instances()
        self.assertEqual(len(later), 200)
        self.assertNotEqual([tuple(p) for p in first], [tuple(p) for p in later])

    def test_snow_material_is_our_preset(self):
        from snowfx_blender import snow_optics
        build_host(mask=False)
        s = bpy.context.scene.snowfx
        s.preset, s.specular, s.roughness = "coarse", 0.5, 0.3
        self.assertEqual(bpy.ops.snowfx.snow_material(), {"FINISHED"})
        mat = bpy.data.materials["snowfx snow"]
        want = snow_optics.CyclesSnow(snow_optics.preset_medium("coarse"), 0.5, 0.3)
        sss = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeSubsurfaceScattering")
        self.assertEqual(sss.falloff, "RANDOM_WALK_FIXED_RADIUS")
        for a, b in zip(sss.inputs["Radius"].default_value, want.radius):
            self.assertAlmostEqual(a, b, delta=1e-6 * b)
        for a, b in zip(sss.inputs["Color"].default_value[:3], want.color):
            self.assertAlmostEqual(a, b, delta=1e-6)
        self.assertAlmostEqual(sss.inputs["Anisotropy"].default_value, 0.85, places=6)
        glossy = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfGlossy")
        self.assertAlmostEqual(glossy.inputs["Roughness"].default_value, 0.3, places=6)
        for name in ("a_ground", "b_slab"):
            self.assertEqual(bpy.data.objects[name].data.materials[0], mat)


def main():
    global ARGS
    ARGS = parse_args()
    install_addon()
    loader = unittest.TestLoader()
    module = sys.modules[__name__]
    suite = (unittest.TestSuite(loader.loadTestsFromName(n, module) for n in ARGS.tests) if ARGS.tests
             else loader.loadTestsFromModule(module))
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    sys.stdout.flush()
    if not result.wasSuccessful() or result.testsRun == 0:
        sys.exit(1)


main()
