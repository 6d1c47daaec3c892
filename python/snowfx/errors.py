"""Exceptions of the binding. A failed plugin call raises the subclass of
`Error` that matches its snowfx_status; str(e) is the plugin's own message
(last_error(), which names the parameter or input)."""
from . import _abi


class Error(Exception):
    """Base class; `status` is the snowfx_status (None for host-side errors)."""

    def __init__(self, message, status=None):
        super().__init__(message)
        self.message = message
        self.status = status


class PluginLoadError(Error):
    """The library cannot be loaded, is not a snowfx plugin, or publishes an invalid table."""


class VersionError(Error):
    """ABI major version mismatch (SNOWFX_ERROR_VERSION)."""


class InvalidArgument(Error, ValueError):
    """A parameter or input is wrong (SNOWFX_ERROR_INVALID_ARGUMENT)."""


class NotFound(Error, LookupError):
    """Unknown generator id (SNOWFX_ERROR_NOT_FOUND)."""


class Cancelled(Error):
    """The host's cancelled() callback stopped the generator (SNOWFX_ERROR_CANCELLED)."""


class OutOfMemory(Error, MemoryError):
    """SNOWFX_ERROR_OUT_OF_MEMORY."""


class InternalError(Error):
    """SNOWFX_ERROR_INTERNAL, or an output that breaks the ABI's rules."""


class OutputError(Error, OSError):
    """SNOWFX_ERROR_OUTPUT (ABI 1.1): a file the generator writes could not be written."""


_BY_STATUS = {
    _abi.ERROR_INVALID_ARGUMENT: InvalidArgument,
    _abi.ERROR_VERSION: VersionError,
    _abi.ERROR_NOT_FOUND: NotFound,
    _abi.ERROR_CANCELLED: Cancelled,
    _abi.ERROR_OUT_OF_MEMORY: OutOfMemory,
    _abi.ERROR_INTERNAL: InternalError,
    _abi.ERROR_OUTPUT: OutputError,
}


def from_status(status, message):
    cls = _BY_STATUS.get(status, InternalError)
    return cls(message or "failed with status %d" % status, status)
