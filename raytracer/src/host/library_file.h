// A plugin library is checked before dlopen() maps it: the dynamic loader
// trusts the file's headers, so a truncated .so (a copy cut short, a full
// disk) dies with SIGBUS inside dlopen, and a FIFO or device blocks it.
#pragma once

#include <string>

namespace snowfx::host {

// Throws PluginError "PATH: not a loadable plugin: <why>" unless `path` is a
// regular file holding a whole ELF shared object for this machine: header,
// program headers, every segment and the section table inside the file.
void check_shared_library(const std::string& path);

}  // namespace snowfx::host
