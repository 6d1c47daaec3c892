#!/usr/bin/env python3
"""Tests of the Python binding (python/snowfx) with plain python3.

Inputs (environment, set by tests/python/extra.cmake): SNOWFX_PLUGIN (the
built plugin), SNOWFX_ABI_LAYOUT (prints the C layout of plugin.h's structs),
SNOWFX_C_HOST (the C99 host of tests/plugin_abi, whose schema listing the
binding must reproduce). A missing input fails the run, saying which.

--no-numpy: numpy is made unimportable first (the binding must work with
plain buffers and sequences); without the flag numpy is required (Debian:
python3-numpy, installed by scripts/install-deps.sh) and its arrays are tested."""
import array
import ctypes
import ctypes.util
import json
import os
import subprocess
import sys
import threading
import unittest

NO_NUMPY = "--no-numpy" in sys.argv
if NO_NUMPY:
    sys.argv.remove("--no-numpy")
    sys.modules["numpy"] = None  # import numpy now raises ImportError

REQUIRED = ("SNOWFX_PLUGIN", "SNOWFX_ABI_LAYOUT", "SNOWFX_C_HOST")
missing = [k for k in REQUIRED if not os.path.exists(os.environ.get(k, ""))]
if missing:
    sys.exit("test_binding: missing inputs: %s (run it through ctest after a build)"
             % ", ".join("%s=%r" % (k, os.environ.get(k, "")) for k in missing))
if not NO_NUMPY:
    try:
        import numpy as np
    except ImportError:
        sys.exit("test_binding: numpy is missing for %s (Debian: python3-numpy; scripts/install-deps.sh "
                 "installs it)" % sys.executable)

import snowfx  # noqa: E402
from snowfx import _abi  # noqa: E402

PLUGIN = os.environ["SNOWFX_PLUGIN"]


def plane(size=4.0, y=0.0, n=1):
    """An n x n grid of a size x size plane at height y facing +Y (flat lists)."""
    pos, idx = [], []
    for j in range(n + 1):
        for i in range(n + 1):
            pos += [-size / 2 + size * i / n, y, -size / 2 + size * j / n]
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 1, a + n + 2
            idx += [a, c, b, b, c, d]  # counter-clockwise seen from +Y
    return pos, idx


def top(mesh):
    return max(mesh.positions[1::3])


class Base(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.plugin = snowfx.Plugin(PLUGIN)

    def cover(self, meshes, **params):
        params.setdefault("sample_spacing", 0.25)
        params.setdefault("rays", 8)
        return self.plugin.generate("cover", meshes, params, seed=1)


class Layout(unittest.TestCase):
    def test_every_struct_matches_the_c_compiler(self):
        c = json.loads(subprocess.check_output([os.environ["SNOWFX_ABI_LAYOUT"]]).decode())
        self.assertEqual(set(c), set(_abi.STRUCTS))
        for name, cls in _abi.STRUCTS.items():
            with self.subTest(struct=name):
                self.assertEqual(ctypes.sizeof(cls), c[name]["size"])
                self.assertEqual({f[0]: getattr(cls, f[0]).offset for f in cls._fields_}, c[name]["fields"])


class Schema(Base):
    def test_plugin_identity(self):
        self.assertEqual(self.plugin.abi[0], snowfx.ABI_VERSION_MAJOR)
        self.assertTrue(self.plugin.name and self.plugin.version)

    def test_schema_equals_what_the_c_host_reads(self):
        """Every generator and parameter as the C99 host prints them (its %g formatting)."""
        text = subprocess.check_output([os.environ["SNOWFX_C_HOST"], PLUGIN]).decode()
        c_gens, cur = {}, None
        for line in text.splitlines():
            if line.startswith("generator "):
                head = line.split()
                cur = c_gens.setdefault(head[1], {"flags": int(head[3].rstrip(",")), "params": []})
            elif line.startswith("  ") and cur is not None and " default " in line:
                name, kind = line.split()[:2]
                cur["params"].append((name, kind, line.split(" default ", 1)[1].strip()))
        self.assertEqual([g.id for g in self.plugin.generators], list(c_gens))
        for g in self.plugin.generators:
            with self.subTest(generator=g.id):
                self.assertEqual(g.flags, c_gens[g.id]["flags"])
                self.assertEqual(g.animated, bool(g.flags & 1))
                ours = []
                for p in g.params:
                    if p.type in ("enum", "string"):
                        d = "'%s'" % p.default
                    elif p.type == "vec3":
                        d = "(%g, %g, %g)" % p.default
                    else:
                        d = "%g" % p.default
                    lo, hi = (p.min, p.max) if p.min is not None else (1e300, -1e300)
                    ours.append((p.name, p.type, "%s [%g, %g] %s" % (d, lo, hi, p.unit)))
                theirs = [(n, k, rest) for n, k, rest in c_gens[g.id]["params"]]
                self.assertEqual([(n, k) for n, k, _ in ours], [(n, k) for n, k, _ in theirs])
                for (n, _, a), (_, _, b) in zip(ours, theirs):
                    self.assertEqual(a.split(), b.split(), n)
                for p in g.params:
                    if p.type == "enum":
                        self.assertIn(p.default, p.choices)

    def test_generator_lookup(self):
        self.assertEqual(self.plugin.generator("cover").param("depth").unit, "m")
        with self.assertRaises(KeyError):
            self.plugin.generator("nope")


class Loading(unittest.TestCase):
    def test_refuses_another_major_version_with_the_plugins_message(self):
        with self.assertRaises(snowfx.VersionError) as e:
            snowfx.Plugin(PLUGIN, abi=(snowfx.ABI_VERSION_MAJOR + 1, 0))
        self.assertIn("major versions must match", str(e.exception))
        self.assertEqual(e.exception.status, _abi.ERROR_VERSION)

    def test_accepts_a_newer_minor_version(self):
        p = snowfx.Plugin(PLUGIN, abi=(snowfx.ABI_VERSION_MAJOR, snowfx.ABI_VERSION_MINOR + 5))
        self.assertTrue(p.generators)

    def test_missing_file(self):
        with self.assertRaises(snowfx.PluginLoadError) as e:
            snowfx.Plugin("/nonexistent/snowfx_snow.so")
        self.assertIn("cannot load plugin /nonexistent/snowfx_snow.so", str(e.exception))

    def test_a_library_that_is_not_a_plugin(self):
        libm = ctypes.util.find_library("m")
        with self.assertRaises(snowfx.PluginLoadError) as e:
            snowfx.Plugin(libm)
        self.assertIn("not a snowfx plugin", str(e.exception))

    def test_open_plugin_from_the_environment(self):
        os.environ["SNOWFX_PLUGIN"] = PLUGIN
        self.assertEqual(snowfx.open_plugin().path, PLUGIN)


class Cover(Base):
    def test_depth_on_planes_at_every_height_and_far_from_the_origin(self):
        for y in (0.0, -3.5, 250.0):
            for offset in ((0, 0, 0), (1000.0, 0, -2000.0)):
                pos, idx = plane(y=0.0)
                t = [1, 0, 0, 0, 1, 0, 0, 0, 1, offset[0], y, offset[2]]
                for depth in (0.05, 0.3):
                    with self.subTest(y=y, offset=offset, depth=depth):
                        out = self.cover([snowfx.Mesh(pos, idx, name="p", object_id=3, transform=t)], depth=depth)
                        self.assertEqual(len(out.meshes), 1)
                        m = out.meshes[0]
                        self.assertEqual(m.source_object, 3)
                        self.assertAlmostEqual(top(m), y + depth, delta=1e-4 * max(1.0, abs(y)))
                        xs = m.positions[0::3]
                        self.assertAlmostEqual(min(xs), offset[0] - 2.0, delta=1e-3 * max(1, abs(offset[0])))
                        self.assertEqual(len(m.attributes["snow_depth"].data), m.vertex_count)
                        self.assertAlmostEqual(max(m.attributes["snow_depth"].data), depth, delta=1e-6)
                        self.assertAlmostEqual(out.stats["max_thickness_m"].value, depth, delta=1e-6)

    def test_rows_transform_equals_the_abi_layout(self):
        pos, idx = plane()
        rows = [[0, 0, 1, 5.0], [0, 1, 0, 2.0], [-1, 0, 0, -7.0], [0, 0, 0, 1]]  # 90 deg about Y
        flat = [0, 0, -1, 0, 1, 0, 1, 0, 0, 5.0, 2.0, -7.0]
        a = self.cover([snowfx.Mesh(pos, idx, transform=rows)], depth=0.1)
        b = self.cover([snowfx.Mesh(pos, idx, transform=flat)], depth=0.1)
        self.assertEqual(a.meshes[0].positions, b.meshes[0].positions)
        self.assertAlmostEqual(top(a.meshes[0]), 2.1, delta=1e-5)

    def test_every_input_form_gives_identical_snow(self):
        pos, idx = plane(n=3)
        ref = self.cover([snowfx.Mesh(pos, idx)], depth=0.2).meshes[0]
        forms = {
            "tuples": (tuple(pos), tuple(idx)),
            "nested": ([pos[i:i + 3] for i in range(0, len(pos), 3)], [idx[i:i + 3] for i in range(0, len(idx), 3)]),
            "array": (array.array("f", pos), array.array("I", idx)),
            "array double/int": (array.array("d", pos), array.array("i", idx)),
            "bytes (read-only)": (array.array("f", pos).tobytes(), array.array("I", idx).tobytes()),
            "memoryview": (memoryview(array.array("f", pos)), memoryview(array.array("I", idx))),
        }
        if not NO_NUMPY:
            forms.update({
                "numpy float32": (np.array(pos, np.float32), np.array(idx, np.uint32)),
                "numpy float64 (n,3)": (np.array(pos).reshape(-1, 3), np.array(idx, np.int64).reshape(-1, 3)),
                "numpy non-contiguous": (np.array(pos, np.float32).reshape(-1, 3)[:, :].T.copy().T,
                                         np.repeat(np.array(idx, np.uint32), 2)[::2]),
            })
        for name, (p, i) in forms.items():
            with self.subTest(form=name):
                if name == "bytes (read-only)":
                    p = memoryview(p).cast("f")
                    i = memoryview(i).cast("I")
                got = self.cover([snowfx.Mesh(p, i)], depth=0.2).meshes[0]
                self.assertEqual(got.positions, ref.positions)
                self.assertEqual(got.indices, ref.indices)


    def test_mask_attribute_keeps_snow_off_black_vertices(self):
        pos, idx = plane(n=8)
        mask = [0.0 if pos[3 * v] < -0.01 else 1.0 for v in range(len(pos) // 3)]
        m = self.cover([snowfx.Mesh(pos, idx, attributes={"mask": mask})], depth=0.2).meshes[0]
        depth = m.attributes["snow_depth"].data
        xs = m.positions[0::3]
        self.assertGreater(max(depth), 0.19)
        for x, d in zip(xs, depth):
            if x < -0.6:  # black half, away from the edge
                self.assertLess(d, 1e-6)
            if x > 0.6:
                self.assertGreater(d, 0.19)
        # Same with (values, components).
        m2 = self.cover([snowfx.Mesh(pos, idx, attributes={"mask": (mask, 1)})], depth=0.2).meshes[0]
        self.assertEqual(m.positions, m2.positions)

    def test_occluder_shades_the_target(self):
        ground = snowfx.Mesh(*plane(size=6, n=6), name="ground", object_id=1)
        roof_p, roof_i = plane(size=2, y=1.0)
        roof_i = [roof_i[k] for t in range(0, len(roof_i), 3) for k in (t, t + 2, t + 1)]  # facing down too
        roof = snowfx.Mesh(roof_p, roof_i, name="roof", object_id=2, flags=snowfx.OCCLUDER)
        out = self.cover([ground, roof], depth=0.1, spread=5, rays=32, sample_spacing=0.1)
        self.assertEqual([m.source_object for m in out.meshes], [1])
        m = out.meshes[0]
        d = m.attributes["snow_depth"].data
        for v in range(m.vertex_count):
            x, z = m.positions[3 * v], m.positions[3 * v + 2]
            if abs(x) < 0.7 and abs(z) < 0.7:
                self.assertLess(d[v], 1e-3, (x, z))
            if abs(x) > 1.6 or abs(z) > 1.6:
                self.assertGreater(d[v], 0.099, (x, z))

    def test_deterministic_and_hash(self):
        pos, idx = plane(n=4)
        mesh = snowfx.Mesh(pos, idx)
        a = self.cover([mesh], depth=0.1)
        b = self.cover([mesh], depth=0.1)
        self.assertEqual(a.meshes[0].positions, b.meshes[0].positions)
        h = self.plugin.output_hash("cover", [mesh], {"depth": 0.1}, seed=1)
        self.assertEqual(h, self.plugin.output_hash("cover", [mesh], {"depth": 0.1}, seed=1))
        self.assertNotEqual(h, self.plugin.output_hash("cover", [mesh], {"depth": 0.1}, seed=2))
        self.assertNotEqual(h, self.plugin.output_hash("cover", [mesh], {"depth": 0.2}, seed=1))

    def test_threads_get_their_own_error_messages(self):
        pos, idx = plane()
        mesh = snowfx.Mesh(pos, idx)
        results = {}

        def run(key, depth):
            try:
                results[key] = top(self.cover([mesh], depth=depth).meshes[0])
            except snowfx.Error as e:
                results[key] = str(e)

        threads = [threading.Thread(target=run, args=(k, d)) for k, d in (("ok", 0.1), ("bad", -1.0), ("ok2", 0.3))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertAlmostEqual(results["ok"], 0.1, places=5)
        self.assertAlmostEqual(results["ok2"], 0.3, places=5)
        self.assertEqual(results["bad"], "cover: depth: expected a value in [0, 1000], got -1")

if not NO_NUMPY:
    class NumpyOutputs(Base):
        def test_numpy_views_of_the_output(self):
            pos, idx = plane()
            m = self.cover([snowfx.Mesh(pos, idx)], depth=0.2).meshes[0]
            p = np.frombuffer(m.positions, np.float32).reshape(-1, 3)
            self.assertEqual(p.shape, (m.vertex_count, 3))
            self.assertAlmostEqual(float(p[:, 1].max()), 0.2, places=6)


class Errors(Base):
    def setUp(self):
        self.mesh = snowfx.Mesh(*plane())

    def message(self, exc_type, **params):
        with self.assertRaises(exc_type) as e:
            self.cover([self.mesh], **params)
        return str(e.exception)

    def test_plugin_messages_name_the_parameter(self):
        self.assertEqual(self.message(snowfx.InvalidArgument, depth=-1),
                         "cover: depth: expected a value in [0, 1000], got -1")
        self.assertEqual(self.message(snowfx.InvalidArgument, depth="deep"), "cover: depth: expected float, got string")
        self.assertEqual(self.message(snowfx.InvalidArgument, rays=2.5), "cover: rays: expected an integer, got 2.5")
        self.assertEqual(self.message(snowfx.InvalidArgument, snow_type="slush"),
                         "cover: snow_type: expected one of fluffy|fine|granular|coarse, got 'slush'")
        self.assertIn("fall_direction: expected a non-zero vector", self.message(snowfx.InvalidArgument,
                                                                               fall_direction=(0, 0, 0)))
        self.assertIn("dpeth: unknown parameter (known: depth,", self.message(snowfx.InvalidArgument, dpeth=0.1))
        self.assertEqual(self.message(snowfx.InvalidArgument, depth=float("nan")),
                         "cover: depth: expected a finite number, got nan")

    def test_invalid_argument_is_a_value_error(self):
        self.assertTrue(issubclass(snowfx.InvalidArgument, ValueError))
        self.assertTrue(issubclass(snowfx.NotFound, LookupError))

    def test_vec3_of_the_wrong_length(self):
        msg = self.message(snowfx.InvalidArgument, fall_direction=(0, -1))
        self.assertEqual(msg, "cover: fall_direction: expected a vec3 (3 numbers), got 2 values")

    def test_unknown_generator(self):
        with self.assertRaises(snowfx.NotFound) as e:
            self.plugin.generate("avalanche", [self.mesh])
        self.assertEqual(str(e.exception), "generate: unknown generator 'avalanche'")

    def test_bad_meshes(self):
        with self.assertRaises(snowfx.InvalidArgument) as e:
            self.cover([snowfx.Mesh([0, 0, 0, 1, 0, 0, 0, 0, 1], [0, 1, 5], name="tri")], depth=0.1)
        self.assertIn("meshes[0] 'tri': indices[2] = 5 is out of range (vertex_count 3)", str(e.exception))
        with self.assertRaises(snowfx.InvalidArgument) as e:
            self.cover([snowfx.Mesh([0, 0, 0, 1, 0, 0, 0, float("inf"), 1], [0, 1, 2], name="tri")], depth=0.1)
        self.assertIn("positions[2] is not finite", str(e.exception))
        with self.assertRaises(ValueError) as e:
            snowfx.Mesh([0, 0, 0, 1], [0, 1, 2], name="odd")
        self.assertIn("mesh 'odd': positions: expected 3 floats per vertex, got 4 values", str(e.exception))
        with self.assertRaises(ValueError):
            snowfx.Mesh([0] * 9, [0, 1], name="odd")
        with self.assertRaises(ValueError):
            snowfx.Mesh([0] * 9, [0, 1, -2])
        with self.assertRaises(ValueError):
            snowfx.Mesh([0] * 9, [0, 1, 2], normals=[0, 1, 0])
        with self.assertRaises(ValueError):
            snowfx.Mesh([0] * 9, [0, 1, 2], attributes={"mask": [1, 1]})
        with self.assertRaises(ValueError):
            snowfx.Mesh([0] * 9, [0, 1, 2], transform=[1, 0, 0])
        with self.assertRaises(TypeError):
            self.plugin.generate("cover", [([0] * 9, [0, 1, 2])])


class Callbacks(Base):
    def test_log_and_progress_reach_python(self):
        logs, progress = [], []
        pos, idx = plane()
        self.plugin.generate("cover", [snowfx.Mesh(pos, idx)], {"depth": 0.1, "sample_spacing": 0.25}, seed=1,
                             log=lambda level, msg: logs.append((level, msg)),
                             progress=lambda stage, f: progress.append((stage, f)))
        self.assertTrue(logs and all(isinstance(m, str) and m for _, m in logs))
        self.assertTrue(all(snowfx.LOG_DEBUG <= lv <= snowfx.LOG_ERROR for lv, _ in logs))
        self.assertTrue(progress and all(0.0 <= f <= 1.0 for _, f in progress))

    def test_cancelled_stops_the_run(self):
        pos, idx = plane()
        with self.assertRaises(snowfx.Cancelled):
            self.plugin.generate("cover", [snowfx.Mesh(pos, idx)], {"depth": 0.1}, cancelled=lambda: True)

    def test_an_exception_in_a_callback_is_raised_by_generate(self):
        pos, idx = plane()

        class Stop(Exception):
            pass

        def progress(stage, f):
            raise Stop(stage)

        with self.assertRaises(Stop):
            self.plugin.generate("cover", [snowfx.Mesh(pos, idx)], {"depth": 0.1}, progress=progress)


class OtherGenerators(Base):
    def test_flakes_prototypes_and_images(self):
        out = self.plugin.generate("flakes", params={"radius": 20, "flake_count": 2, "image_size": 16,
                                                     "arrange": True}, seed=3)
        self.assertEqual(len(out.prototypes), 2)
        for p in out.prototypes:
            self.assertGreater(p.triangle_count, 0)
            self.assertEqual(p.material, "ice")
            xs = p.positions[0::3]
            self.assertAlmostEqual(max(xs) - min(xs), 0.003, delta=0.0015)  # diameter 3 mm
        self.assertEqual(len(out.images), 2)
        for im in out.images:
            self.assertEqual(len(im.pixels), im.width * im.height * im.channels)
            self.assertEqual(im.width, 16)
        self.assertEqual(out.instances[0].count, 2)
        self.assertEqual(len(out.instances[0].transform(1)), 12)

    def test_snowfall_instances(self):
        out = self.plugin.generate("snowfall", params={"count": 300, "radius": 12, "flake_count": 3,
                                                       "aggregate_count": 2, "aggregate_crystals": 4,
                                                       "box_min": (10, 0, 10), "box_max": (12, 2, 12)},
                                   seed=2, time=1.5, shutter=1 / 48.0, fps=24)
        self.assertEqual(len(out.prototypes), 3 + 2)  # crystals, then the physical model's clumps
        inst = out.instances[0]
        self.assertEqual(inst.count, 300)
        self.assertGreaterEqual(inst.motion_steps, 1)
        self.assertEqual(len(inst.transforms), 12 * inst.count * inst.motion_steps)
        self.assertTrue(all(i < 5 for i in inst.prototype_ids))
        for i in range(inst.count):
            t = inst.transform(i)
            self.assertTrue(9.9 <= t[9] <= 12.1 and -0.1 <= t[10] <= 2.1 and 9.9 <= t[11] <= 12.1, t[9:])

    def test_mold_is_a_closed_mesh(self):
        out = self.plugin.generate("mold", [snowfx.Mesh(*plane(size=1))], {"depth": 0.1, "voxel_size": 0.02,
                                                                           "sample_spacing": 0.1}, seed=1)
        m = out.meshes[0]
        edges = {}
        for t in range(m.triangle_count):
            a, b, c = m.indices[3 * t:3 * t + 3]
            for e in ((a, b), (b, c), (c, a)):
                edges[e] = edges.get(e, 0) + 1
        for (a, b), n in edges.items():
            self.assertEqual(n, 1)
            self.assertIn((b, a), edges)  # every edge has its twin: watertight, consistently wound
        self.assertAlmostEqual(top(m), 0.1, delta=0.03)


if __name__ == "__main__":
    print("python %s, numpy %s" % (sys.version.split()[0], "blocked" if NO_NUMPY else np.__version__))
    unittest.main(verbosity=2)
