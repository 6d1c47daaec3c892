#include "color/ocio.h"

#include <OpenColorIO/OpenColorIO.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>

namespace OCIO = OCIO_NAMESPACE;

namespace snowfx::color {
namespace {

const char* kDisplay = "sRGB";

struct State {
    std::mutex mutex;
    OCIO::ConstConfigRcPtr config;
    std::map<std::string, OCIO::ConstCPUProcessorRcPtr> processors;
};

State& state() {
    static State s;
    return s;
}

OCIO::ConstConfigRcPtr config_locked(State& s) {
    if (!s.config) {
        const std::string path = config_path();
        try {
            s.config = OCIO::Config::CreateFromFile(path.c_str());
            s.config->validate();
        } catch (const OCIO::Exception& e) {
            throw std::runtime_error(path + ": cannot load OpenColorIO config: " + e.what());
        }
    }
    return s.config;
}

// key "view:<name>" or "cs:<name>"
OCIO::ConstCPUProcessorRcPtr processor(const std::string& key, bool is_view, const std::string& name) {
    State& s = state();
    std::lock_guard<std::mutex> lock(s.mutex);
    auto it = s.processors.find(key);
    if (it != s.processors.end()) return it->second;
    OCIO::ConstConfigRcPtr cfg = config_locked(s);
    OCIO::ConstProcessorRcPtr proc;
    try {
        if (is_view) {
            bool found = false;
            for (int i = 0; i < cfg->getNumViews(kDisplay); ++i)
                if (name == cfg->getView(kDisplay, i)) found = true;
            if (!found) throw std::runtime_error("unknown OCIO view '" + name + "' (expected \"Standard\" or \"ACES 1.0 SDR\")");
            auto t = OCIO::DisplayViewTransform::Create();
            t->setSrc(OCIO::ROLE_SCENE_LINEAR);
            t->setDisplay(kDisplay);
            t->setView(name.c_str());
            proc = cfg->getProcessor(t);
        } else {
            if (!cfg->getColorSpace(name.c_str()))
                throw std::runtime_error("unknown OCIO colour space '" + name + "' in " + config_path());
            proc = cfg->getProcessor(name.c_str(), OCIO::ROLE_SCENE_LINEAR);
        }
    } catch (const OCIO::Exception& e) {
        throw std::runtime_error(std::string("OpenColorIO: ") + e.what());
    }
    auto cpu = proc->getDefaultCPUProcessor();
    s.processors[key] = cpu;
    return cpu;
}

void apply(const OCIO::ConstCPUProcessorRcPtr& cpu, float* rgb, size_t pixels) {
    // Chunks keep the image descriptor's dimensions within int range.
    const size_t chunk = 1 << 20;
    for (size_t start = 0; start < pixels; start += chunk) {
        const size_t n = std::min(chunk, pixels - start);
        OCIO::PackedImageDesc desc(rgb + 3 * start, long(n), 1, 3);
        cpu->apply(desc);
    }
}

}  // namespace

std::string config_path() {
    if (const char* env = std::getenv("SNOWFX_OCIO")) if (*env) return env;
    return SNOWFX_OCIO_CONFIG;
}

std::vector<std::string> views() {
    State& s = state();
    std::lock_guard<std::mutex> lock(s.mutex);
    auto cfg = config_locked(s);
    std::vector<std::string> out;
    for (int i = 0; i < cfg->getNumViews(kDisplay); ++i) out.push_back(cfg->getView(kDisplay, i));
    return out;
}

void apply_view(float* rgb, size_t pixels, const std::string& view) {
    apply(processor("view:" + view, true, view), rgb, pixels);
}

void to_scene_linear(float* rgb, size_t pixels, const std::string& colorspace) {
    apply(processor("cs:" + colorspace, false, colorspace), rgb, pixels);
}

}  // namespace snowfx::color
