"""Plugin parameters <-> Blender properties, without bpy (tested with plain python3).

The plugin's schema is the single description of each parameter (name, type,
default, range, unit, doc); the add-on builds its Blender properties from it
(properties.py) and converts their values back here:

  * spatial vectors (directions, velocities, box corners) are shown in
    Blender's axes (Z up) and sent in snowfx's (Y up): SPATIAL below;
  * Blender stores float properties in single precision, so a typed 0.04
    comes back as 0.03999999910593033; the add-on sends the shortest decimal
    that rounds to the same float32 (0.04), i.e. what was typed, so that a
    cover made in Blender equals `snowfx generate` with the same numbers."""
import struct

from . import axes

# Vector parameters that live in world space (converted between axes).
SPATIAL = {"fall_direction", "wind_direction", "wind", "pour_position"}
# Box corners: converted together (a Blender box's min/max are not a snowfx box's).
BOXES = (("box_min", "box_max"),)


def float32_decimal(x):
    """The shortest decimal that rounds to the same float32 as x (as float)."""
    x = float(x)
    f32 = struct.unpack("f", struct.pack("f", x))[0]
    if f32 != f32 or f32 in (float("inf"), float("-inf")):
        return f32
    for digits in range(1, 10):
        d = float("%.*g" % (digits, f32))
        if struct.unpack("f", struct.pack("f", d))[0] == f32:
            return d
    return f32


def to_plugin(schema_params, values):
    """{name: value} for the plugin from {name: Blender value} (names the schema
    does not know are passed on unchanged, for the plugin to reject)."""
    kinds = {p.name: p.type for p in schema_params}
    out = {}
    for name, v in values.items():
        kind = kinds.get(name)
        if kind == "float":
            v = float32_decimal(v)
        elif kind == "vec3":
            v = tuple(float32_decimal(c) for c in v)
            if name in SPATIAL:
                v = axes.to_snowfx(v)
        elif kind == "int":
            v = int(v)
        elif kind == "bool":
            v = bool(v)
        out[name] = v
    for lo, hi in BOXES:
        if lo in out and hi in out:
            out[lo], out[hi] = axes.box_to_snowfx(out[lo], out[hi])
    return out


def blender_default(param):
    """A parameter's default as the Blender property shows it (Blender axes)."""
    if param.type == "vec3" and param.name in SPATIAL:
        return axes.to_blender(param.default)
    if param.type == "vec3":
        for lo, hi in BOXES:
            if param.name in (lo, hi):
                return None  # the pair is converted together: see box_defaults
    return param.default


def box_defaults(params):
    """{name: Blender default} of the box corner pairs."""
    by_name = {p.name: p for p in params}
    out = {}
    for lo, hi in BOXES:
        if lo in by_name and hi in by_name:
            out[lo], out[hi] = axes.box_to_blender(by_name[lo].default, by_name[hi].default)
    return out


def label(param):
    """UI label: 'Fall direction', 'Spread (deg)'."""
    text = param.name.replace("_", " ")
    text = text[:1].upper() + text[1:]
    if param.unit and param.unit not in ("m",):  # metres show as a length unit in Blender
        text += " (%s)" % param.unit
    return text
