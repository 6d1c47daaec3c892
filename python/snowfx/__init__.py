"""snowfx: a pure-Python binding of the snowfx plugin C ABI (ctypes, no
compiled extension: it runs in any CPython 3.7+, Blender's included).

    import snowfx
    plugin = snowfx.Plugin("build/plugins/snowfx_snow.so")
    plane = snowfx.Mesh(positions=[-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2], indices=[0, 2, 1, 0, 3, 2])
    out = plugin.generate("cover", [plane], {"depth": 0.2}, seed=1)
    out.meshes[0].positions        # array('f'), world space, Y up, metres

See docs/python.md."""
from ._abi import (ABI_VERSION_MAJOR, ABI_VERSION_MINOR, LOG_DEBUG, LOG_ERROR, LOG_INFO, LOG_WARNING)
from .errors import (Cancelled, Error, InternalError, InvalidArgument, NotFound, OutOfMemory, OutputError,
                     PluginLoadError, VersionError)
from .meshes import (OCCLUDER, TARGET, Attribute, Image, Instances, Mesh, Output, OutputMesh, Points, Stat)
from .plugin import LOG_LEVEL_NAMES, Plugin, open_plugin
from .schema import Generator, Param

__all__ = [
    "ABI_VERSION_MAJOR", "ABI_VERSION_MINOR", "LOG_DEBUG", "LOG_INFO", "LOG_WARNING", "LOG_ERROR",
    "LOG_LEVEL_NAMES", "Error", "PluginLoadError", "VersionError", "InvalidArgument", "NotFound", "Cancelled",
    "OutOfMemory", "OutputError", "InternalError", "Mesh", "TARGET", "OCCLUDER", "Output", "OutputMesh", "Points",
    "Instances", "Image", "Stat", "Attribute", "Plugin", "open_plugin", "Generator", "Param",
]
