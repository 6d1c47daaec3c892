// Textures (scene TextureDesc): constant colour; image (OpenImageIO, bilinear,
// repeat, converted to linear Rec.709 through OpenColorIO from its colour
// space; looked up by the hit's uv, v up); procedural noise: Perlin fBm of the
// world position, lerp(color_a, color_b, 0.5 + 0.5·fbm(p·frequency));
// attribute: a per-vertex mesh attribute ("color", "snow_depth" ...) interpolated
// with the hit's barycentrics, 1 component -> grey, 3 -> RGB; where the hit mesh
// lacks it (or it has another component count, or the hit is not a mesh) the
// texture's constant `value` (scene key "fallback") is returned.
#pragma once

#include "render/geometry/hit.h"
#include "scene/param_table.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace snowfx::render {

class Texture {
public:
    virtual ~Texture() = default;
    virtual glm::vec3 eval(const SurfaceHit& h) const = 0;
    virtual bool is_constant() const { return false; }
};

// A material's texture, read without a virtual call when it is constant
// (most are: the call and its return were ~0.7 % of a bench render).
class TextureLookup {
public:
    explicit TextureLookup(std::shared_ptr<const Texture> t)
        : texture_(std::move(t)), constant_(texture_->is_constant()),
          value_(constant_ ? texture_->eval(SurfaceHit{}) : glm::vec3(0.0f)) {}
    glm::vec3 operator()(const SurfaceHit& h) const { return constant_ ? value_ : texture_->eval(h); }

private:
    std::shared_ptr<const Texture> texture_;
    bool constant_;
    glm::vec3 value_;
};

struct Image {
    int width = 0, height = 0;
    std::vector<float> rgb;  // linear Rec.709, row 0 = top
    glm::vec3 texel(int x, int y) const {
        const size_t i = 3 * (size_t(y) * width + x);
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

// Loads an image as linear RGB (grey replicated, alpha dropped). Throws
// std::runtime_error naming the file on failure.
Image load_image_linear(const std::string& path, const std::string& colorspace);

// Shares decoded images between materials of one frame.
class TextureCache {
public:
    std::shared_ptr<const Image> image(const std::string& path, const std::string& colorspace);

private:
    std::mutex mutex_;
    std::map<std::string, std::shared_ptr<const Image>> images_;
};

std::shared_ptr<const Texture> make_texture(const TextureDesc& desc, TextureCache* cache);

}  // namespace snowfx::render
