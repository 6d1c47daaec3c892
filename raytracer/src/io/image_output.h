// Images written by OpenImageIO through an AtomicFile (output_file.h): the
// writer talks to an IOProxy over the temporary file's descriptor, so every
// byte it writes is checked by us, whatever the format plugin does with the
// result of its own writes and of close().
#pragma once

#include <OpenImageIO/imageio.h>

#include <string>

namespace snowfx::io {

// Writes `pixels` (of `type`, interleaved, spec.nchannels per pixel) in the
// format of `path`'s extension (or `format`, e.g. "openexr"). Throws
// OutputError naming the path on any failure; the target is untouched then.
void write_image_atomic(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* pixels,
                        const std::string& format = "");

}  // namespace snowfx::io
