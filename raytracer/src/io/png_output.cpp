#include "io/png_output.h"

#include "io/output_file.h"
#include "scene/errors.h"

#include <png.h>

#include <string_view>
#include <vector>

namespace snowfx::io {

void write_png_atomic(const std::string& path, int width, int height, int channels, const uint8_t* pixels) {
    static const uint32_t formats[] = {PNG_FORMAT_GRAY, PNG_FORMAT_GA, PNG_FORMAT_RGB, PNG_FORMAT_RGBA};
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4)
        throw OutputError(path + ": cannot write a " + std::to_string(width) + "x" + std::to_string(height) + " PNG of " +
                          std::to_string(channels) + " channels");
    check_output_target(path);  // before encoding: a refused target costs nothing
    // libpng's simplified API: no setjmp/longjmp crosses our frames; errors
    // come back in image.message.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = formats[channels - 1];
    const png_int_32 stride = png_int_32(width) * channels;
    // The bound of the encoded size: one encoding pass, not two.
    png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(image);
    std::vector<uint8_t> bytes(size);
    if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, pixels, stride, nullptr))
        throw OutputError(path + ": cannot encode PNG: " + image.message);
    write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), size));
}

}  // namespace snowfx::io
