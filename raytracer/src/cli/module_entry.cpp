// The command module's entry point (command_module.h): its registry and the
// image writer `snowfx flake` uses for formats other than PNG.
#include "cli/command_module.h"

#include "io/image_output.h"

#include <exception>

namespace snowfx::cli {
namespace {

std::string write_image(const std::string& path, int width, int height, int channels, const float* pixels,
                        bool eight_bit) {
    try {
        const OIIO::ImageSpec spec(width, height, channels, eight_bit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
        io::write_image_atomic(path, spec, OIIO::TypeDesc::FLOAT, pixels);
        return "";
    } catch (const std::exception& e) {  // exceptions do not cross the module's boundary
        return e.what();
    }
}

const CommandModule kModule{kCommandModuleAbi, &commands, &write_image};

}  // namespace
}  // namespace snowfx::cli

extern "C" __attribute__((visibility("default"))) const snowfx::cli::CommandModule* snowfx_command_module() {
    return &snowfx::cli::kModule;
}
