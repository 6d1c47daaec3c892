# Blender 3.4 side of the Real Snow peer comparison (compare_real_snow.sh runs it):
#   blender -b --factory-startup --python real_snow_dragon.py -- SCENE.json OUT.png SPP
# Rebuilds scenes/dragon.json in Blender -- the same dragon scan and
# transform, ground, camera, sun and sky, the same bronze and ground colours --
# covers the dragon with the bundled Real Snow add-on (bpy.ops.snow.create)
# and renders it with Cycles (CPU, no denoising, no adaptive sampling, the
# "Standard" view, as snowfx's default PNG). snowfx is Y-up, Blender Z-up:
# (x, y, z) -> (x, -z, y). Real Snow's height has a hard minimum of 0.1 m;
# the scene's cover depth (0.04 m) is below it, so the minimum is used.
# The ground snow is a slab as deep as the scene's ground cover, with Real
# Snow's own snow material: covering a 14 m plane with Real Snow metaballs
# would take ~10^6 of them.
import json
import math
import os
import sys
import time

import bpy
from mathutils import Matrix, Vector

argv = sys.argv[sys.argv.index("--") + 1:]
scene_path, out_png, spp = argv[0], argv[1], int(argv[2])
scene = json.load(open(scene_path))
scene_dir = os.path.dirname(os.path.abspath(scene_path))

Y_UP_TO_Z_UP = Matrix(((1, 0, 0, 0), (0, 0, -1, 0), (0, 1, 0, 0), (0, 0, 0, 1)))


def to_blender(v):
    return Vector((v[0], -v[2], v[1]))


def diffuse(name, rgb):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1)
    bsdf.inputs["Specular"].default_value = 0.0
    bsdf.inputs["Roughness"].default_value = 1.0
    return m


def object_by_name(name):
    return next(o for o in scene["objects"] if o["name"] == name)


bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.preferences.addon_enable(module="real_snow")
bpy.ops.preferences.addon_enable(module="io_mesh_ply")
s = bpy.context.scene

# The dragon: the scan with the scene's transform.
dragon_desc = object_by_name("dragon")
bpy.ops.import_mesh.ply(filepath=os.path.join(scene_dir, dragon_desc["file"]))
dragon = bpy.context.selected_objects[0]
t = dragon_desc["transform"]
dragon.matrix_world = (Y_UP_TO_Z_UP @ Matrix.Translation(Vector(t["translate"])) @
                       Matrix.Diagonal(Vector((*t["scale"], 1))))
mats = scene["materials"]
dragon.data.materials.append(diffuse("bronze", mats["bronze"]["color"]))

# Ground plane and its snow.
g = object_by_name("ground")
bpy.ops.mesh.primitive_plane_add(size=1)
ground = bpy.context.active_object
ground.scale = (g["width"], g["depth"], 1)
ground.data.materials.append(diffuse("ground", mats["ground"]["color"]))

# Real Snow on the dragon.
bpy.ops.object.select_all(action="DESELECT")
dragon.select_set(True)
bpy.context.view_layer.objects.active = dragon
s.snow.height = 0.1          # the add-on's minimum
s.snow.coverage = 100
s.snow.vertices = False
start = time.time()
bpy.ops.snow.create()
print("real_snow: snow.create took %.1f s" % (time.time() - start))
snow = bpy.data.objects["Snow"] if "Snow" in bpy.data.objects else bpy.context.selected_objects[0]
snow_material = snow.data.materials[0]
dg = bpy.context.evaluated_depsgraph_get()
print("real_snow: snow mesh %d faces" % len(snow.evaluated_get(dg).data.polygons))

# The depth of the generator that covers the ground (one cover generator may
# cover the dragon and the ground together).
ground_gen = next((x for x in scene["generators"] if "ground" in x.get("targets", [])
                   or x.get("target") == "ground"), None)
if ground_gen is None:
    sys.exit("real_snow_dragon: no generator covers the ground in " + scene_path)
ground_snow_depth = ground_gen["params"]["depth"]
bpy.ops.mesh.primitive_cube_add(size=1)
slab = bpy.context.active_object
slab.scale = (g["width"], g["depth"], ground_snow_depth)
slab.location = (0, 0, ground_snow_depth / 2)
slab.data.materials.append(snow_material)

# Camera: position, look_at, vertical field of view.
c = scene["camera"]
cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(c["fov"])
cam = bpy.data.objects.new("camera", cam_data)
s.collection.objects.link(cam)
cam.location = to_blender(c["position"])
cam.rotation_euler = (to_blender(c["look_at"]) - cam.location).to_track_quat("-Z", "Y").to_euler()
s.camera = cam

# Sun (irradiance on a plane facing it, colour, angular diameter) and sky.
sun_desc = next(l for l in scene["lights"] if l["type"] == "sun")
el, az = math.radians(sun_desc["elevation"]), math.radians(sun_desc["azimuth"])
to_sun = to_blender((math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)))
sun_data = bpy.data.lights.new("sun", "SUN")
sun_data.energy = sun_desc["irradiance"]
sun_data.color = sun_desc["color"]
sun_data.angle = math.radians(sun_desc["angular_diameter"])
sun = bpy.data.objects.new("sun", sun_data)
s.collection.objects.link(sun)
sun.rotation_euler = to_sun.to_track_quat("Z", "Y").to_euler()  # the light shines along -Z
sky = next(l for l in scene["lights"] if l["type"] == "sky")
world = bpy.data.worlds.new("sky")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (*sky["radiance"], 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
s.world = world

r = scene["render"]
s.render.engine = "CYCLES"
s.cycles.device = "CPU"
s.cycles.samples = spp
s.cycles.use_adaptive_sampling = False
s.cycles.use_denoising = False
s.cycles.max_bounces = r.get("max_depth", 8)
s.render.resolution_x, s.render.resolution_y = r["width"], r["height"]
s.render.resolution_percentage = 100
s.render.threads_mode = "FIXED"
s.render.threads = os.cpu_count() or 2
s.view_settings.view_transform = "Standard"
s.view_settings.look = "None"
s.view_settings.exposure = r.get("exposure", 0.0)
s.render.image_settings.file_format = "PNG"
s.render.image_settings.color_depth = "8"
s.render.filepath = out_png
start = time.time()
bpy.ops.render.render(write_still=True)
print("real_snow: Cycles render %d spp took %.1f s -> %s" % (spp, time.time() - start, out_png))
