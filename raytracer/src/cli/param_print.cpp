#include "cli/param_print.h"

#include "scene/param_reader.h"

#include <algorithm>
#include <string>
#include <vector>

namespace snowfx::cli {

void print_param_table(FILE* out, const ParamTable& table) {
    std::vector<std::vector<std::string>> rows = {{"name", "type", "default", "range", "unit", "doc"}};
    for (auto& s : table) rows.push_back({s.name, param_type_name(s.type), default_text(s), range_text(s), s.unit, s.doc});
    size_t w[5] = {0, 0, 0, 0, 0};
    for (auto& r : rows)
        for (size_t c = 0; c < 5; ++c) w[c] = std::max(w[c], r[c].size());
    for (auto& r : rows) {
        std::fputs("  ", out);
        for (size_t c = 0; c < 5; ++c) std::fprintf(out, "%-*s  ", int(w[c]), r[c].c_str());
        std::fprintf(out, "%s\n", r[5].c_str());
    }
}

}  // namespace snowfx::cli
