// Input files are read only when they are regular files. A FIFO would block
// the reader forever, /dev/zero (or a link to it) never ends, a directory
// "opens" but holds no bytes: each is refused with a one-line InputError
// before anything waits on it or allocates for it.
#pragma once

#include <cstdint>
#include <string>

namespace snowfx::io {

// "" for a regular file (links followed), else what it is: "missing",
// "a directory", "a FIFO (named pipe)", "a character device", ...
std::string file_kind(const std::string& path);

// Throws InputError "PATH: expected a regular file, got a FIFO (named pipe)"
// ("PATH: no such file" when missing). `what` names it: "mesh file".
void require_regular_file(const std::string& path, const std::string& what = "file");

// Size of a regular file (require_regular_file first).
uint64_t regular_file_size(const std::string& path, const std::string& what = "file");

// The whole file. The descriptor is opened non-blocking and checked with
// fstat before any read, so a FIFO swapped in after a check is refused too.
std::string read_regular_file(const std::string& path, const std::string& what = "file");

}  // namespace snowfx::io
