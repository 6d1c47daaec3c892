// SIGINT, SIGTERM and SIGUSR1 stop a render cleanly: the handler only sets
// the cancel flag the renderer and plugin poll; the command then flushes
// the partial frame and exits with 128 + the signal number.
#pragma once

#include <atomic>

namespace snowfx::cli {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& install_cancel_handlers();
// The signal that set the flag (0: none).
int cancel_signal();

}  // namespace snowfx::cli
