"""ctypes mirror of plugin/include/snowfx/plugin.h, ABI 1.1.

One class per C struct, fields in the header's order with the header's types
(C enums are `int` on every ABI we build for). The layouts are checked field by
field against the C compiler's offsetof/sizeof by tests/python (abi_layout).
Nothing here calls the plugin: see plugin.py.
"""
import ctypes as C

ABI_VERSION_MAJOR = 1
ABI_VERSION_MINOR = 1
ENTRY_NAME = "snowfx_plugin_entry"

# snowfx_status
OK = 0
ERROR_INVALID_ARGUMENT = 1
ERROR_VERSION = 2
ERROR_NOT_FOUND = 3
ERROR_CANCELLED = 4
ERROR_OUT_OF_MEMORY = 5
ERROR_INTERNAL = 6
ERROR_OUTPUT = 7  # 1.1: a file the generator writes (the mold's vdb_path) could not be written

# snowfx_param_type
PARAM_BOOL = 0
PARAM_INT = 1
PARAM_FLOAT = 2
PARAM_VEC3 = 3
PARAM_ENUM = 4
PARAM_STRING = 5
PARAM_TYPE_NAMES = {PARAM_BOOL: "bool", PARAM_INT: "int", PARAM_FLOAT: "float", PARAM_VEC3: "vec3",
                    PARAM_ENUM: "enum", PARAM_STRING: "string"}

GENERATOR_ANIMATED = 1

# snowfx_log_level
LOG_DEBUG = 0
LOG_INFO = 1
LOG_WARNING = 2
LOG_ERROR = 3

MESH_TARGET = 1
MESH_OCCLUDER = 2

c_enum = C.c_int
c_float_p = C.POINTER(C.c_float)
c_uint32_p = C.POINTER(C.c_uint32)


class ParamDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("type", c_enum),
                ("default_number", C.c_double * 3), ("default_string", C.c_char_p),
                ("min_value", C.c_double), ("max_value", C.c_double), ("enum_values", C.c_char_p),
                ("unit", C.c_char_p), ("doc", C.c_char_p)]


class GeneratorDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("id", C.c_char_p), ("doc", C.c_char_p), ("flags", C.c_uint32),
                ("param_count", C.c_uint32), ("params", C.POINTER(ParamDesc))]


LogFn = C.CFUNCTYPE(None, C.c_void_p, c_enum, C.c_char_p)
ProgressFn = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_double)
CancelledFn = C.CFUNCTYPE(C.c_int, C.c_void_p)


class Host(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("user", C.c_void_p), ("log", LogFn), ("progress", ProgressFn),
                ("cancelled", CancelledFn),
                # 1.1: bytes the generator may use (0: the plugin's default, 80 % of the machine's)
                ("memory_limit", C.c_uint64)]


class ParamValue(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("type", c_enum),
                ("number", C.c_double * 3), ("string", C.c_char_p)]


class Attribute(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("components", C.c_uint32),
                ("data", c_float_p)]


class MeshIn(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("object_id", C.c_uint32),
                ("flags", C.c_uint32), ("transform", C.c_float * 12), ("vertex_count", C.c_uint32),
                ("positions", c_float_p), ("normals", c_float_p), ("uvs", c_float_p),
                ("triangle_count", C.c_uint32), ("indices", c_uint32_p), ("attribute_count", C.c_uint32),
                ("attributes", C.POINTER(Attribute))]


class GenerateInput(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("mesh_count", C.c_uint32), ("meshes", C.POINTER(MeshIn)),
                ("param_count", C.c_uint32), ("params", C.POINTER(ParamValue)), ("seed", C.c_uint64),
                ("frame", C.c_int32), ("time", C.c_double), ("shutter", C.c_double), ("fps", C.c_double),
                ("host", C.POINTER(Host))]


class MeshOut(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("material", C.c_char_p),
                ("source_object", C.c_int32), ("vertex_count", C.c_uint32), ("positions", c_float_p),
                ("normals", c_float_p), ("uvs", c_float_p), ("triangle_count", C.c_uint32),
                ("indices", c_uint32_p), ("attribute_count", C.c_uint32), ("attributes", C.POINTER(Attribute))]


class PointsOut(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("material", C.c_char_p),
                ("count", C.c_uint32), ("xyzr", c_float_p)]


class InstancesOut(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("count", C.c_uint32),
                ("motion_steps", C.c_uint32), ("prototype_ids", c_uint32_p), ("transforms", c_float_p)]


class ImageOut(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("width", C.c_uint32),
                ("height", C.c_uint32), ("channels", C.c_uint32), ("pixels", c_float_p)]


class Stat(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("value", C.c_double), ("unit", C.c_char_p)]


class ParticleMediumOut(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("name", C.c_char_p), ("instances", C.c_uint32),
                ("particle_min", C.c_float * 3), ("particle_max", C.c_float * 3),
                ("medium_min", C.c_float * 3), ("medium_max", C.c_float * 3),
                ("number_density", C.c_double), ("prototype_discs", c_float_p),
                ("disc_pixels", C.c_float), ("medium_pixels", C.c_float)]


class Output(C.Structure):
    _fields_ = [("struct_size", C.c_uint32),
                ("mesh_count", C.c_uint32), ("meshes", C.POINTER(MeshOut)),
                ("points_count", C.c_uint32), ("points", C.POINTER(PointsOut)),
                ("prototype_count", C.c_uint32), ("prototypes", C.POINTER(MeshOut)),
                ("instances_count", C.c_uint32), ("instances", C.POINTER(InstancesOut)),
                ("image_count", C.c_uint32), ("images", C.POINTER(ImageOut)),
                ("stat_count", C.c_uint32), ("stats", C.POINTER(Stat)),
                ("medium_count", C.c_uint32), ("media", C.POINTER(ParticleMediumOut))]  # ABI 1.1


GeneratorFn = C.CFUNCTYPE(C.POINTER(GeneratorDesc), C.c_uint32)
GenerateFn = C.CFUNCTYPE(c_enum, C.c_char_p, C.POINTER(GenerateInput), C.POINTER(C.c_void_p))
ResultOutputFn = C.CFUNCTYPE(C.POINTER(Output), C.c_void_p)
ReleaseFn = C.CFUNCTYPE(None, C.c_void_p)
OutputHashFn = C.CFUNCTYPE(c_enum, C.c_char_p, C.POINTER(GenerateInput), C.POINTER(C.c_uint64))
LastErrorFn = C.CFUNCTYPE(C.c_char_p)


class PluginApi(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("abi_major", C.c_uint32), ("abi_minor", C.c_uint32),
                ("plugin_name", C.c_char_p), ("plugin_version", C.c_char_p), ("generator_count", C.c_uint32),
                ("generator", GeneratorFn), ("generate", GenerateFn), ("result_output", ResultOutputFn),
                ("release", ReleaseFn), ("output_hash", OutputHashFn), ("last_error", LastErrorFn)]


EntryFn = C.CFUNCTYPE(c_enum, C.c_uint32, C.c_uint32, C.POINTER(C.POINTER(PluginApi)),
                      C.POINTER(C.c_char_p))

# Every struct of the header, by its C name (for the layout test).
STRUCTS = {
    "snowfx_param_desc": ParamDesc, "snowfx_generator_desc": GeneratorDesc, "snowfx_host": Host,
    "snowfx_param_value": ParamValue, "snowfx_attribute": Attribute, "snowfx_mesh_in": MeshIn,
    "snowfx_generate_input": GenerateInput, "snowfx_mesh_out": MeshOut, "snowfx_points_out": PointsOut,
    "snowfx_instances_out": InstancesOut, "snowfx_image_out": ImageOut, "snowfx_stat": Stat, "snowfx_particle_medium_out": ParticleMediumOut,
    "snowfx_output": Output, "snowfx_plugin_api": PluginApi,
}


def has_field(struct, cls, field):
    """True when a plugin struct's struct_size covers `field` of our layout."""
    f = getattr(cls, field)
    return struct.struct_size >= f.offset + f.size


def text(b):
    """A C string from the plugin as str ('' for NULL)."""
    return b.decode("utf-8", "replace") if b else ""


def element(pointer, index, cls, what, error):
    """Element `index` of a plugin array of `cls`, read with the plugin's stride
    (the first element's struct_size: a newer minor version may append fields).
    Raises `error` for a NULL array or a layout older than ABI 1.0."""
    if not pointer:
        raise error("%s: NULL array" % what)
    first = pointer[0]
    stride = first.struct_size
    if stride < C.sizeof(cls):
        raise error("%s: struct_size %d is smaller than ABI 1.0's %d" % (what, stride, C.sizeof(cls)))
    if index == 0:
        return first
    item = cls.from_address(C.addressof(first) + index * stride)
    if item.struct_size != stride:
        raise error("%s[%d].struct_size differs from [0]" % (what, index))
    return item
