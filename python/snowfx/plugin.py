"""Opening a snowfx plugin and calling it through the C ABI.

The checks follow the C++ host (raytracer/src/host/plugin_host.cpp): the
entry point is asked for the ABI this binding was written against (1.1; the
plugin refuses another major version with its own message), the function
table must be large enough to hold last_error, its major version must be ours,
and every generator and parameter description must be well formed.

The plugin's generate() runs with the GIL released (ctypes), on the plugin's
own threads; the host callbacks (log, progress, cancelled) take the GIL when
the plugin calls them, from any of those threads."""
import ctypes as C
import logging
import numbers
import os

from . import _abi, schema
from .errors import Error, PluginLoadError, VersionError, from_status
from .meshes import Mesh, Output

_LOG = logging.getLogger("snowfx")
_LOG_LEVELS = {_abi.LOG_DEBUG: logging.DEBUG, _abi.LOG_INFO: logging.INFO, _abi.LOG_WARNING: logging.WARNING,
               _abi.LOG_ERROR: logging.ERROR}
LOG_LEVEL_NAMES = {_abi.LOG_DEBUG: "debug", _abi.LOG_INFO: "info", _abi.LOG_WARNING: "warning",
                   _abi.LOG_ERROR: "error"}


def _default_log(level, message):
    _LOG.log(_LOG_LEVELS.get(level, logging.ERROR), "%s", message)


class Plugin:
    """A loaded plugin: name, version, abi (major, minor), path, generators.

    Plugin(path) opens the shared library at `path`. `abi` is the version the
    host announces to the entry point (tests use it to check the refusal)."""

    def __init__(self, path, abi=(_abi.ABI_VERSION_MAJOR, _abi.ABI_VERSION_MINOR)):
        self.path = os.fspath(path)
        try:
            self._lib = C.CDLL(self.path, mode=os.RTLD_NOW | os.RTLD_LOCAL)
        except OSError as e:
            raise PluginLoadError("cannot load plugin %s: %s" % (self.path, e))
        try:
            entry = _abi.EntryFn((_abi.ENTRY_NAME, self._lib))
        except AttributeError:
            raise PluginLoadError("%s: not a snowfx plugin (no %s symbol)" % (self.path, _abi.ENTRY_NAME))
        api = C.POINTER(_abi.PluginApi)()
        error = C.c_char_p()
        status = entry(abi[0], abi[1], C.byref(api), C.byref(error))
        if status != _abi.OK or not api:
            why = _abi.text(error.value) or "status %d" % status
            cls = VersionError if status == _abi.ERROR_VERSION else PluginLoadError
            raise cls("%s: plugin refused ABI %d.%d: %s" % (self.path, abi[0], abi[1], why), status)
        # Read struct_size alone first: the rest may not exist in an older table.
        size = C.cast(api, C.POINTER(C.c_uint32)).contents.value
        last = _abi.PluginApi.last_error
        if size < last.offset + last.size:
            raise PluginLoadError("%s: plugin function table too small (struct_size %d)" % (self.path, size))
        self._api = api.contents
        if self._api.abi_major != _abi.ABI_VERSION_MAJOR:
            raise VersionError("%s: plugin ABI major version %d, this host needs %d"
                               % (self.path, self._api.abi_major, _abi.ABI_VERSION_MAJOR), _abi.ERROR_VERSION)
        self.name = _abi.text(self._api.plugin_name)
        self.version = _abi.text(self._api.plugin_version)
        self.abi = (self._api.abi_major, self._api.abi_minor)
        gens = []
        for i in range(self._api.generator_count):
            try:
                gens.append(schema.read_generator(self._api.generator(i), i))
            except PluginLoadError as e:
                raise PluginLoadError("%s: %s" % (self.path, e))
        self.generators = tuple(gens)

    def __repr__(self):
        return "Plugin(%r: %s %s, ABI %d.%d)" % (self.path, self.name, self.version, self.abi[0], self.abi[1])

    def generator(self, id):
        """The Generator with this id (KeyError listing the ids otherwise)."""
        for g in self.generators:
            if g.id == id:
                return g
        raise KeyError("plugin %s has no generator %r (it has: %s)"
                       % (self.name, id, ", ".join(g.id for g in self.generators)))

    # ---- calls -------------------------------------------------------------

    def generate(self, generator, meshes=(), params=None, seed=0, frame=0, time=0.0, shutter=0.0, fps=24.0,
                 log=_default_log, progress=None, cancelled=None):
        """Runs a generator and returns its Output (copied; the plugin's result
        is released before this returns).

        meshes     Mesh objects; params {name: value} (parameters not given take
        the schema default); log(level, message), progress(stage, fraction),
        cancelled() -> bool: host callbacks (None to leave one out). An
        exception raised in a callback cancels the run and is re-raised here.
        Errors: the snowfx.Error subclass of the plugin's status, with its message."""
        call = _Call(self, generator, meshes, params, seed, frame, time, shutter, fps, log, progress, cancelled)
        result = C.c_void_p()
        status = self._api.generate(generator.encode("utf-8"), C.byref(call.input), C.byref(result))
        message = _abi.text(self._api.last_error())  # thread-local: read right after the call
        call.reraise()
        if status != _abi.OK or not result:
            raise from_status(status if status != _abi.OK else _abi.ERROR_INTERNAL, message)
        try:
            out = self._api.result_output(result)
            if not out:
                raise from_status(_abi.ERROR_INTERNAL, "%s: no output" % generator)
            if not _abi.has_field(out.contents, _abi.Output, "stats"):
                raise from_status(_abi.ERROR_INTERNAL, "%s: output struct too small" % generator)
            return Output(out.contents)
        finally:
            self._api.release(result)

    def output_hash(self, generator, meshes=(), params=None, seed=0, frame=0, time=0.0, shutter=0.0, fps=24.0):
        """The plugin's 64-bit hash of everything that determines the output
        (equal hashes: equal outputs, for caching)."""
        call = _Call(self, generator, meshes, params, seed, frame, time, shutter, fps, None, None, None)
        h = C.c_uint64()
        status = self._api.output_hash(generator.encode("utf-8"), C.byref(call.input), C.byref(h))
        if status != _abi.OK:
            raise from_status(status, _abi.text(self._api.last_error()))
        return h.value


def _param_value(gen, name, value):
    """A snowfx_param_value. The schema decides the type where the Python
    value allows it; otherwise the value's own type is sent and the plugin's
    validation names the mismatch (its message, as for any other host)."""
    spec = None
    if gen is not None:
        for p in gen.params:
            if p.name == name:
                spec = p
    v = _abi.ParamValue()
    v.struct_size = C.sizeof(_abi.ParamValue)
    v.name = name.encode("utf-8")
    kind = spec.type if spec else None
    if isinstance(value, str):
        v.type = _abi.PARAM_ENUM if kind == "enum" else _abi.PARAM_STRING
        v.string = value.encode("utf-8")
    elif isinstance(value, bool):
        v.type = _abi.PARAM_BOOL
        v.number[0] = 1.0 if value else 0.0
    elif isinstance(value, numbers.Real):  # int, float, numpy scalars
        if kind == "bool":
            v.type = _abi.PARAM_BOOL
        elif kind == "int" or (kind is None and isinstance(value, numbers.Integral)):
            v.type = _abi.PARAM_INT
        else:
            v.type = _abi.PARAM_FLOAT  # for a vec3/enum/string parameter the plugin names the mismatch
        v.number[0] = float(value)
    else:
        try:
            items = [float(x) for x in value]
        except (TypeError, ValueError):
            raise from_status(_abi.ERROR_INVALID_ARGUMENT, "%s: %s: expected a %s, got %s"
                              % (gen.id if gen else "?", name, kind or "number, string or 3 numbers",
                                 type(value).__name__))
        if len(items) != 3:
            raise from_status(_abi.ERROR_INVALID_ARGUMENT, "%s: %s: expected a vec3 (3 numbers), got %d values"
                              % (gen.id if gen else "?", name, len(items)))
        v.type = _abi.PARAM_VEC3
        v.number[:] = items
    return v


class _Call:
    """The C input of one call and every object it points into (kept alive
    until the call returns), plus the callbacks' first exception."""

    def __init__(self, plugin, generator, meshes, params, seed, frame, time, shutter, fps, log, progress,
                 cancelled):
        try:
            gen = plugin.generator(generator)
        except KeyError:
            gen = None  # the plugin reports the unknown id itself
        self.keep = []
        self.error = None
        meshes = list(meshes)
        for i, m in enumerate(meshes):
            if not isinstance(m, Mesh):
                raise TypeError("meshes[%d]: expected a snowfx.Mesh, got %s" % (i, type(m).__name__))
        c_meshes = (_abi.MeshIn * max(1, len(meshes)))()
        for i, m in enumerate(meshes):
            c_meshes[i] = m.to_c(self.keep)
        values = [_param_value(gen, name, value) for name, value in (params or {}).items()]
        c_params = (_abi.ParamValue * max(1, len(values)))(*values)
        self.keep += [c_meshes, c_params, values]

        inp = _abi.GenerateInput()
        inp.struct_size = C.sizeof(_abi.GenerateInput)
        inp.mesh_count = len(meshes)
        inp.meshes = c_meshes if meshes else None
        inp.param_count = len(values)
        inp.params = c_params if values else None
        inp.seed = int(seed)
        inp.frame = int(frame)
        inp.time, inp.shutter, inp.fps = float(time), float(shutter), float(fps)
        if log or progress or cancelled:
            host = _abi.Host()
            host.struct_size = C.sizeof(_abi.Host)
            if log:
                host.log = _abi.LogFn(lambda user, level, msg: self._guard(log, level, _abi.text(msg)))
            if progress:
                host.progress = _abi.ProgressFn(lambda user, stage, f: self._guard(progress, _abi.text(stage), f))
            # Also present without a user callback when log/progress are set: an
            # exception in them stops the run through it.
            host.cancelled = _abi.CancelledFn(lambda user: self._cancelled(cancelled))
            self.keep += [host, host.log, host.progress, host.cancelled]
            inp.host = C.pointer(host)
        self.input = inp

    def _guard(self, fn, *args):
        if self.error is not None:
            return
        try:
            fn(*args)
        except BaseException as e:  # noqa: B902 - re-raised by reraise()
            self.error = e

    def _cancelled(self, fn):
        if self.error is not None:
            return 1
        if fn is None:
            return 0
        try:
            return 1 if fn() else 0
        except BaseException as e:  # noqa: B902
            self.error = e
            return 1

    def reraise(self):
        if self.error is not None:
            e, self.error = self.error, None
            raise e


def open_plugin(path=None):
    """Plugin at `path`, or at $SNOWFX_PLUGIN when path is None."""
    path = path or os.environ.get("SNOWFX_PLUGIN")
    if not path:
        raise Error("no plugin path given and SNOWFX_PLUGIN is not set")
    return Plugin(path)
