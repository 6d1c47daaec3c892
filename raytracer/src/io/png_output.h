// 8-bit PNG through libpng, written like every output (output_file.h):
// encoded in memory, then one AtomicFile. For what must start fast and
// never load OpenImageIO (`snowfx flake`'s default image).
#pragma once

#include <cstdint>
#include <string>

namespace snowfx::io {

// Writes `pixels` (8-bit, interleaved, `channels` = 1 grey, 2 grey + alpha,
// 3 RGB or 4 RGBA per pixel, rows top to bottom). Throws OutputError naming
// the path on any failure; the target is untouched then.
void write_png_atomic(const std::string& path, int width, int height, int channels, const uint8_t* pixels);

}  // namespace snowfx::io
