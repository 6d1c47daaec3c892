// Test helper: an orthographic splat of grains written as an 8-bit RGB PNG,
// so settled piles can be looked at. Uncompressed deflate (stored blocks):
// no image library needed in the plugin's tests.
#pragma once

#include <glm/glm.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace grains_test {

inline uint32_t crc32(const uint8_t* d, size_t n, uint32_t c = 0xffffffffu) {
    for (size_t i = 0; i < n; ++i) {
        c ^= d[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c;
}

inline bool write_png(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb) {
    std::vector<uint8_t> raw;
    for (int y = 0; y < h; ++y) {
        raw.push_back(0);
        raw.insert(raw.end(), rgb.begin() + size_t(y) * w * 3, rgb.begin() + size_t(y + 1) * w * 3);
    }
    std::vector<uint8_t> z = {0x78, 0x01};
    for (size_t off = 0; off < raw.size() || off == 0; off += 65535) {
        size_t n = std::min<size_t>(65535, raw.size() - off);
        z.push_back(off + n >= raw.size() ? 1 : 0);
        z.push_back(uint8_t(n)), z.push_back(uint8_t(n >> 8));
        z.push_back(uint8_t(~n)), z.push_back(uint8_t(~n >> 8));
        z.insert(z.end(), raw.begin() + off, raw.begin() + off + n);
        if (raw.empty()) break;
    }
    uint32_t a = 1, b = 0;
    for (uint8_t c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    uint32_t adler = b << 16 | a;
    for (int k = 3; k >= 0; --k) z.push_back(uint8_t(adler >> (8 * k)));
    std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    auto be32 = [&](std::vector<uint8_t>& v, uint32_t x) {
        for (int k = 3; k >= 0; --k) v.push_back(uint8_t(x >> (8 * k)));
    };
    auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
        be32(out, uint32_t(data.size()));
        std::vector<uint8_t> td(type, type + 4);
        td.insert(td.end(), data.begin(), data.end());
        out.insert(out.end(), td.begin(), td.end());
        be32(out, crc32(td.data(), td.size()) ^ 0xffffffffu);
    };
    std::vector<uint8_t> ihdr;
    be32(ihdr, uint32_t(w)), be32(ihdr, uint32_t(h));
    ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
    chunk("IHDR", ihdr);
    chunk("IDAT", z);
    chunk("IEND", {});
    std::string tmp = path + ".tmp";
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return false;
    bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
    ok = std::fclose(f) == 0 && ok;
    return ok && std::rename(tmp.c_str(), path.c_str()) == 0;
}

// Splats grains seen along -view_axis (0 = x, 1 = y, 2 = z) onto the other
// two axes, nearest grain wins, shaded like a lit sphere.
inline bool splat_grains(const std::string& path, const std::vector<glm::vec3>& pos, const std::vector<float>& rad,
                         int view_axis, int width = 512) {
    int ax = view_axis == 0 ? 2 : 0, ay = view_axis == 1 ? 2 : 1;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (size_t i = 0; i < pos.size(); ++i) lo = glm::min(lo, pos[i] - rad[i]), hi = glm::max(hi, pos[i] + rad[i]);
    if (pos.empty()) lo = glm::vec3(0), hi = glm::vec3(1);
    float sx = hi[ax] - lo[ax], sy = hi[ay] - lo[ay];
    float scale = float(width) / std::max(sx, 1e-9f);
    int height = std::max(1, int(std::ceil(sy * scale)));
    std::vector<uint8_t> rgb(size_t(width) * height * 3, 30);
    std::vector<float> depth(size_t(width) * height, -1e30f);
    for (size_t i = 0; i < pos.size(); ++i) {
        float cx = (pos[i][ax] - lo[ax]) * scale, cy = (hi[ay] - pos[i][ay]) * scale, cr = rad[i] * scale;
        float zc = pos[i][view_axis];
        for (int y = std::max(0, int(cy - cr)); y <= std::min(height - 1, int(cy + cr)); ++y)
            for (int x = std::max(0, int(cx - cr)); x <= std::min(width - 1, int(cx + cr)); ++x) {
                float dx = (x + 0.5f - cx) / cr, dy = (y + 0.5f - cy) / cr, q = dx * dx + dy * dy;
                if (q > 1) continue;
                float nz = std::sqrt(1 - q), z = zc + nz * rad[i];
                size_t k = size_t(y) * width + x;
                if (z <= depth[k]) continue;
                depth[k] = z;
                float shade = std::clamp(0.25f + 0.75f * (0.3f * -dx + 0.5f * -dy + 0.8f * nz), 0.0f, 1.0f);
                rgb[3 * k] = uint8_t(200 * shade), rgb[3 * k + 1] = uint8_t(215 * shade),
                rgb[3 * k + 2] = uint8_t(255 * shade);
            }
    }
    return write_png(path, width, height, rgb);
}

}  // namespace grains_test
