// Lane bookkeeping of the wavefront's stages: lanes grouped by a key (the
// light a lane samples, the material it scatters off) so that each group is
// one batched call, with lane order kept inside a group (a path's result
// must not depend on its batch).
#pragma once

#include <cstddef>
#include <vector>

namespace snowfx::render {

// A counting sort of lanes by group: group[j] ∈ [0, n_groups] is lane j's;
// lane j goes to place slot[j], and group g's places end at end[g].
inline void group_lanes(const std::vector<int>& group, size_t n_groups, std::vector<int>* slot,
                        std::vector<int>* end) {
    const size_t n = group.size();
    end->assign(n_groups + 2, 0);
    slot->resize(n);
    int* e = end->data();
    const int* g = group.data();
    for (size_t j = 0; j < n; ++j) ++e[g[j] + 1];
    for (size_t k = 0; k <= n_groups; ++k) e[k + 1] += e[k];  // e[k]: group k's start
    for (size_t j = 0; j < n; ++j) (*slot)[j] = e[g[j]]++;
}

}  // namespace snowfx::render
