// Clipping host triangles to a vertical prism (see host_clip.h).
#include "grains/host_clip.h"

namespace snowfx::plugin::grains {

void clip_to_columns(const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& idx, const glm::vec2& lo,
                     const glm::vec2& hi, std::vector<glm::vec3>& out_pos, std::vector<uint32_t>& out_idx) {
    // The four side planes as (axis, bound, keep the side below it?).
    struct Side {
        int axis;  // 0: x, 2: z
        float bound;
        bool below;
    };
    const Side sides[4] = {{0, lo.x, false}, {0, hi.x, true}, {2, lo.y, false}, {2, hi.y, true}};
    auto inside = [](const glm::vec3& p, const Side& s) { return s.below ? p[s.axis] <= s.bound : p[s.axis] >= s.bound; };
    std::vector<glm::vec3> poly, next;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        poly = {pos[idx[t]], pos[idx[t + 1]], pos[idx[t + 2]]};
        bool all_in = true;
        for (const Side& s : sides)
            for (auto& p : poly) all_in = all_in && inside(p, s);
        if (!all_in) {
            for (const Side& s : sides) {
                next.clear();
                for (size_t k = 0; k < poly.size(); ++k) {
                    const glm::vec3 a = poly[k], b = poly[(k + 1) % poly.size()];
                    const bool ia = inside(a, s), ib = inside(b, s);
                    if (ia) next.push_back(a);
                    if (ia != ib) {  // the edge crosses the side: its crossing point
                        const float f = (s.bound - a[s.axis]) / (b[s.axis] - a[s.axis]);
                        glm::vec3 c = a + f * (b - a);
                        c[s.axis] = s.bound;
                        next.push_back(c);
                    }
                }
                poly.swap(next);
                if (poly.size() < 3) break;
            }
            if (poly.size() < 3) continue;
        }
        const uint32_t base = uint32_t(out_pos.size());
        out_pos.insert(out_pos.end(), poly.begin(), poly.end());
        for (uint32_t k = 1; k + 1 < poly.size(); ++k) out_idx.insert(out_idx.end(), {base, base + k, base + k + 1});
    }
}

}  // namespace snowfx::plugin::grains
