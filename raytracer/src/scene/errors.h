// Errors about bad input (scene files, mesh files, -D overrides). The message
// is complete and one line: "FILE: /json/path: what was expected, got what".
// The command line maps InputError to exit code 3.
#pragma once

#include <stdexcept>
#include <string>

namespace snowfx {

struct InputError : std::runtime_error { using std::runtime_error::runtime_error; };

}  // namespace snowfx

namespace snowfx {
// An output file could not be written (exit code 4).
struct OutputError : std::runtime_error { using std::runtime_error::runtime_error; };
}  // namespace snowfx
