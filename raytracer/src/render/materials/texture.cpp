#include "render/materials/texture.h"

#include "color/ocio.h"
#include "scene/geometry.h"
#include "snowfx/common/perlin.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace snowfx::render {
namespace {

class ConstantTexture : public Texture {
public:
    explicit ConstantTexture(const glm::vec3& v) : v_(v) {}
    glm::vec3 eval(const SurfaceHit&) const override { return v_; }
    bool is_constant() const override { return true; }

private:
    glm::vec3 v_;
};

class ImageTexture : public Texture {
public:
    explicit ImageTexture(std::shared_ptr<const Image> img) : img_(std::move(img)) {}
    glm::vec3 eval(const SurfaceHit& h) const override {
        const Image& im = *img_;
        const float x = (h.uv.x - std::floor(h.uv.x)) * im.width - 0.5f;
        const float y = (1 - (h.uv.y - std::floor(h.uv.y))) * im.height - 0.5f;
        const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
        const float fx = x - x0, fy = y - y0;
        auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
        const int xa = wrap(x0, im.width), xb = wrap(x0 + 1, im.width);
        const int ya = wrap(y0, im.height), yb = wrap(y0 + 1, im.height);
        return (1 - fy) * ((1 - fx) * im.texel(xa, ya) + fx * im.texel(xb, ya)) +
               fy * ((1 - fx) * im.texel(xa, yb) + fx * im.texel(xb, yb));
    }

private:
    std::shared_ptr<const Image> img_;
};

class NoiseTexture : public Texture {
public:
    explicit NoiseTexture(const TextureDesc& d)
        : a_(d.color_a), b_(d.color_b), freq_(float(d.frequency)), octaves_(d.octaves), noise_(d.seed) {}
    glm::vec3 eval(const SurfaceHit& h) const override {
        const glm::vec3 q = h.p * freq_;
        const float t = std::clamp(0.5f + 0.5f * noise_.fbm(q.x, q.y, q.z, octaves_), 0.0f, 1.0f);
        return a_ + t * (b_ - a_);
    }

private:
    glm::vec3 a_, b_;
    float freq_;
    int octaves_;
    common::Perlin<float> noise_;
};

// Per-vertex mesh attribute, interpolated with the hit's barycentrics.
class AttributeTexture : public Texture {
public:
    AttributeTexture(std::string name, const glm::vec3& fallback) : name_(std::move(name)), fallback_(fallback) {}
    glm::vec3 eval(const SurfaceHit& h) const override {
        if (!h.mesh) return fallback_;
        const VertexAttribute* a = h.mesh->attribute(name_);
        if (!a || (a->components != 1 && a->components != 3)) return fallback_;
        const size_t nc = a->components;
        if (a->data.size() < h.mesh->positions.size() * nc) return fallback_;  // malformed: never read past it
        const uint32_t* tri = &h.mesh->indices[3 * size_t(h.prim_id)];
        const float w[3] = {1 - h.bary.x - h.bary.y, h.bary.x, h.bary.y};
        glm::vec3 c(0.0f);
        for (int k = 0; k < 3; ++k) {
            const float* v = &a->data[tri[k] * nc];
            c += w[k] * (nc == 1 ? glm::vec3(v[0]) : glm::vec3(v[0], v[1], v[2]));
        }
        return c;
    }

private:
    std::string name_;
    glm::vec3 fallback_;
};

}  // namespace

Image load_image_linear(const std::string& path, const std::string& colorspace) {
    OIIO::ImageBuf buf(path);
    if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT))
        throw std::runtime_error(path + ": cannot read image: " + buf.geterror());
    const OIIO::ImageSpec& spec = buf.spec();
    Image img;
    img.width = spec.width;
    img.height = spec.height;
    img.rgb.resize(size_t(img.width) * img.height * 3);
    const int nc = spec.nchannels;
    std::vector<float> px(size_t(img.width) * img.height * nc);
    buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, px.data());
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
        for (int c = 0; c < 3; ++c) img.rgb[3 * i + c] = px[i * nc + std::min(c, nc < 3 ? 0 : c)];
    try {
        color::to_scene_linear(img.rgb.data(), size_t(img.width) * img.height, colorspace);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": " + e.what());
    }
    return img;
}

std::shared_ptr<const Image> TextureCache::image(const std::string& path, const std::string& colorspace) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string key = colorspace + "|" + path;
    auto it = images_.find(key);
    if (it != images_.end()) return it->second;
    auto img = std::make_shared<const Image>(load_image_linear(path, colorspace));
    images_[key] = img;
    return img;
}

std::shared_ptr<const Texture> make_texture(const TextureDesc& d, TextureCache* cache) {
    if (d.kind == "constant") return std::make_shared<ConstantTexture>(glm::vec3(d.value));
    if (d.kind == "image") {
        TextureCache local;
        auto img = (cache ? cache : &local)->image(d.path, d.colorspace);
        return std::make_shared<ImageTexture>(img);
    }
    if (d.kind == "noise") return std::make_shared<NoiseTexture>(d);
    if (d.kind == "attribute") return std::make_shared<AttributeTexture>(d.attribute, glm::vec3(d.value));
    throw std::runtime_error("unknown texture kind '" + d.kind + "' (expected constant, image, noise or attribute)");
}

}  // namespace snowfx::render
