// PLY import. The header is parsed line by line; the body is read by one
// element loop templated on an ASCII or a binary cursor over the whole file
// in memory (std::from_chars per token: the 34 MB Stanford dragon imports
// in well under a second).
#include "scene/mesh_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <vector>

namespace snowfx {

namespace {

enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64 };

bool parse_type(std::string_view s, PlyType& t) {
    static const std::pair<const char*, PlyType> names[] = {
        {"char", PlyType::I8},    {"int8", PlyType::I8},     {"uchar", PlyType::U8},   {"uint8", PlyType::U8},
        {"short", PlyType::I16},  {"int16", PlyType::I16},   {"ushort", PlyType::U16}, {"uint16", PlyType::U16},
        {"int", PlyType::I32},    {"int32", PlyType::I32},   {"uint", PlyType::U32},   {"uint32", PlyType::U32},
        {"float", PlyType::F32},  {"float32", PlyType::F32}, {"double", PlyType::F64}, {"float64", PlyType::F64}};
    for (auto& [n, ty] : names)
        if (s == n) return t = ty, true;
    return false;
}

bool is_integer_type(PlyType t) { return t != PlyType::F32 && t != PlyType::F64; }

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::F32;
    bool is_list = false;
    PlyType count_type = PlyType::U8;
};

struct PlyElement {
    std::string name;
    size_t count = 0;
    std::vector<PlyProperty> props;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

struct Header {
    Format format = Format::Ascii;
    std::vector<PlyElement> elements;
    size_t body_offset = 0;
    size_t body_line = 0;  // line number of the first body line
};

std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
        if (j > i) w.push_back(line.substr(i, j - i));
        i = j;
    }
    return w;
}

Header parse_header(std::string_view data, const std::string& name) {
    Header h;
    size_t pos = 0, line_no = 0;
    auto fail = [&](const std::string& what) -> void {
        throw InputError(name + ": line " + std::to_string(line_no) + ": " + what);
    };
    auto next_line = [&](std::string_view& line) {
        if (pos >= data.size()) return false;
        size_t e = data.find('\n', pos);
        if (e == std::string_view::npos) e = data.size();
        line = data.substr(pos, e - pos);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos = e + 1;
        ++line_no;
        return true;
    };
    std::string_view line;
    if (!next_line(line) || line != "ply") throw InputError(name + ": not a PLY file (the first line is not \"ply\")");
    bool have_format = false;
    while (true) {
        if (!next_line(line)) throw InputError(name + ": truncated PLY header (no end_header)");
        auto w = split_words(line);
        if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "end_header") break;
        if (w[0] == "format") {
            if (w.size() != 3) fail("expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
            if (w[1] == "ascii") h.format = Format::Ascii;
            else if (w[1] == "binary_little_endian") h.format = Format::BinaryLE;
            else if (w[1] == "binary_big_endian") h.format = Format::BinaryBE;
            else fail("unknown PLY format \"" + std::string(w[1]) + "\"");
            if (w[2] != "1.0") fail("unsupported PLY version \"" + std::string(w[2]) + "\" (expected 1.0)");
            have_format = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) fail("expected \"element NAME COUNT\"");
            PlyElement e;
            e.name = std::string(w[1]);
            auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
                fail("element count \"" + std::string(w[2]) + "\" is not a non-negative integer");
            h.elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (h.elements.empty()) fail("property before any element");
            PlyProperty p;
            if (w.size() == 5 && w[1] == "list") {
                p.is_list = true;
                if (!parse_type(w[2], p.count_type) || !is_integer_type(p.count_type))
                    fail("list count type \"" + std::string(w[2]) + "\" is not an integer type");
                if (!parse_type(w[3], p.type)) fail("unknown property type \"" + std::string(w[3]) + "\"");
                p.name = std::string(w[4]);
            } else if (w.size() == 3) {
                if (!parse_type(w[1], p.type)) fail("unknown property type \"" + std::string(w[1]) + "\"");
                p.name = std::string(w[2]);
            } else {
                fail("expected \"property TYPE NAME\" or \"property list COUNT_TYPE TYPE NAME\"");
            }
            h.elements.back().props.push_back(std::move(p));
        } else {
            fail("unknown header keyword \"" + std::string(w[0]) + "\"");
        }
    }
    if (!have_format) throw InputError(name + ": PLY header has no format line");
    h.body_offset = std::min(pos, data.size());  // "end_header" may end the file without a newline
    h.body_line = line_no + 1;
    return h;
}

// ---- cursors -------------------------------------------------------------------

struct Context {
    const std::string& file;
    const char* element = "";
    size_t index = 0;
    std::string where() const { return std::string(element) + " " + std::to_string(index); }
};

struct AsciiCursor {
    const char* p;
    const char* end;
    size_t line;
    Context& ctx;

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(ctx.file + ": line " + std::to_string(line) + ": " + ctx.where() + ": " + what);
    }
    void skip_space() {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) {
            if (*p == '\n') ++line;
            ++p;
        }
    }
    std::string token_text() const {
        const char* e = p;
        while (e < end && e - p < 20 && *e != ' ' && *e != '\n' && *e != '\r' && *e != '\t') ++e;
        return std::string(p, e);
    }
    void at_token() {
        skip_space();
        if (p >= end)
            fail("unexpected end of file (the header declares more data: truncated file?)");
    }
    void check_end(const char* q) {
        if (q < end && *q != ' ' && *q != '\t' && *q != '\r' && *q != '\n') fail("expected a number, got \"" + token_text() + "\"");
        p = q;
    }
    double number(PlyType t) {
        at_token();
        if (is_integer_type(t)) return double(integer(t));
        double v;
        auto r = std::from_chars(p, end, v);
        if (r.ec == std::errc::result_out_of_range) v = std::strtod(std::string(p, r.ptr).c_str(), nullptr);
        else if (r.ec != std::errc()) fail("expected a number, got \"" + token_text() + "\"");
        check_end(r.ptr);
        return v;
    }
    int64_t integer(PlyType) {
        at_token();
        int64_t v;
        auto r = std::from_chars(p, end, v);
        if (r.ec != std::errc()) fail("expected an integer, got \"" + token_text() + "\"");
        check_end(r.ptr);
        return v;
    }
    std::string location() const { return "line " + std::to_string(line) + ": "; }
    // An element ends its line: a value left on it means more values than
    // the header's properties (reported on this line, not the next element's).
    void end_element(size_t properties) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
        if (p < end && *p != '\n')
            fail("unexpected value \"" + token_text() + "\" after the " + std::to_string(properties) +
                 " properties the header declares");
    }
    // Nothing but blanks may follow the last element.
    void at_end() {
        skip_space();
        if (p < end)
            throw InputError(ctx.file + ": line " + std::to_string(line) + ": unexpected data \"" + token_text() +
                             "\" after the last element the header declares (does it declare too few " +
                             ctx.element + " elements?)");
    }
};

struct BinaryCursor {
    const unsigned char* p;
    const unsigned char* end;
    bool swap;
    Context& ctx;

    [[noreturn]] void fail(const std::string& what) const { throw InputError(ctx.file + ": " + ctx.where() + ": " + what); }
    template <typename T>
    T read() {
        if (size_t(end - p) < sizeof(T))
            fail("unexpected end of file (the header declares more data: truncated file?)");
        unsigned char b[sizeof(T)];
        std::memcpy(b, p, sizeof(T));
        p += sizeof(T);
        if (swap)
            for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        T v;
        std::memcpy(&v, b, sizeof(T));
        return v;
    }
    int64_t integer(PlyType t) {
        switch (t) {
        case PlyType::I8: return read<int8_t>();
        case PlyType::U8: return read<uint8_t>();
        case PlyType::I16: return read<int16_t>();
        case PlyType::U16: return read<uint16_t>();
        case PlyType::I32: return read<int32_t>();
        case PlyType::U32: return read<uint32_t>();
        case PlyType::F32: return int64_t(read<float>());
        case PlyType::F64: return int64_t(read<double>());
        }
        return 0;
    }
    double number(PlyType t) {
        if (t == PlyType::F32) return read<float>();
        if (t == PlyType::F64) return read<double>();
        return double(integer(t));
    }
    std::string location() const { return ""; }
    void end_element(size_t) {}
    void at_end() {
        if (p != end)
            throw InputError(ctx.file + ": " + std::to_string(end - p) +
                             " bytes after the last element the header declares (does it declare too few " +
                             ctx.element + " elements?)");
    }
};

// Where one vertex property goes.
enum Slot : int { kPos = 0, kNormal = 3, kUV = 6, kColor = 8, kAttr = 100, kSkip = -1 };

int vertex_slot(const std::string& n) {
    static const std::pair<const char*, int> slots[] = {
        {"x", kPos},          {"y", kPos + 1},         {"z", kPos + 2},     {"nx", kNormal},  {"ny", kNormal + 1},
        {"nz", kNormal + 2},  {"u", kUV},              {"v", kUV + 1},      {"s", kUV},       {"t", kUV + 1},
        {"texture_u", kUV},   {"texture_v", kUV + 1},  {"red", kColor},     {"green", kColor + 1},
        {"blue", kColor + 2}, {"r", kColor},           {"g", kColor + 1},   {"b", kColor + 2}};
    for (auto& [name, s] : slots)
        if (n == name) return s;
    return kAttr;
}

double integer_scale(PlyType t) {
    switch (t) {
    case PlyType::U8: return 1.0 / 255.0;
    case PlyType::U16: return 1.0 / 65535.0;
    default: return 1.0;
    }
}

template <typename Cursor>
void read_body(Cursor& c, const Header& h, TriangleMesh& m, size_t vertex_count) {
    Context& ctx = c.ctx;
    for (const PlyElement& e : h.elements) {
        ctx.element = e.name.c_str();
        if (e.name == "vertex") {
            std::vector<int> slot(e.props.size());
            std::vector<size_t> attr_of(e.props.size());
            bool has[4] = {false, false, false, false};  // pos, normal, uv, color
            int has_mask[4] = {0, 0, 0, 0};
            for (size_t i = 0; i < e.props.size(); ++i) {
                const PlyProperty& p = e.props[i];
                slot[i] = p.is_list ? kSkip : vertex_slot(p.name);
                if (slot[i] == kAttr) {
                    attr_of[i] = m.attributes.size();
                    m.attributes.push_back({p.name, 1, {}});
                    m.attributes.back().data.resize(e.count);
                } else if (slot[i] >= 0) {
                    int group = slot[i] < kNormal ? 0 : slot[i] < kUV ? 1 : slot[i] < kColor ? 2 : 3;
                    has[group] = true;
                    has_mask[group] |= 1 << (slot[i] - (group == 0 ? kPos : group == 1 ? kNormal : group == 2 ? kUV : kColor));
                }
            }
            if (has_mask[0] != 7) throw InputError(ctx.file + ": PLY vertex element lacks x, y or z");
            m.positions.resize(e.count);
            if (has[1] && has_mask[1] == 7) m.normals.resize(e.count); else has[1] = false;
            if (has[2] && has_mask[2] == 3) m.uvs.resize(e.count); else has[2] = false;
            float* color = nullptr;
            if (has[3] && has_mask[3] == 7) {
                m.attributes.push_back({"color", 3, std::vector<float>(e.count * 3)});
                color = m.attributes.back().data.data();
            }
            for (size_t v = 0; v < e.count; ++v) {
                ctx.index = v;
                for (size_t i = 0; i < e.props.size(); ++i) {
                    const PlyProperty& p = e.props[i];
                    if (p.is_list) {
                        int64_t n = c.integer(p.count_type);
                        if (n < 0) c.fail("negative list length " + std::to_string(n));
                        for (int64_t k = 0; k < n; ++k) c.number(p.type);
                        continue;
                    }
                    double x = c.number(p.type);
                    int s = slot[i];
                    if (s < kNormal) m.positions[v][s] = float(x);
                    else if (s < kUV) { if (has[1]) m.normals[v][s - kNormal] = float(x); }
                    else if (s < kColor) { if (has[2]) m.uvs[v][s - kUV] = float(x); }
                    else if (s < kAttr) { if (color) color[v * 3 + size_t(s - kColor)] = float(x * integer_scale(p.type)); }
                    else m.attributes[attr_of[i]].data[v] = float(x);
                }
                const glm::vec3& q = m.positions[v];
                if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
                    c.fail("coordinate is not a finite number (NaN or infinite)");
                if (has[1] && !(std::isfinite(m.normals[v].x) && std::isfinite(m.normals[v].y) && std::isfinite(m.normals[v].z)))
                    c.fail("normal is not a finite number (NaN or infinite)");
                c.end_element(e.props.size());
            }
        } else if (e.name == "face") {
            int index_prop = -1;
            for (size_t i = 0; i < e.props.size(); ++i)
                if (e.props[i].is_list && (e.props[i].name == "vertex_indices" || e.props[i].name == "vertex_index")) {
                    index_prop = int(i);
                    break;
                }
            if (index_prop < 0) throw InputError(ctx.file + ": PLY face element has no vertex_indices list");
            m.indices.reserve(e.count * 3);
            for (size_t f = 0; f < e.count; ++f) {
                ctx.index = f;
                for (size_t i = 0; i < e.props.size(); ++i) {
                    const PlyProperty& p = e.props[i];
                    if (!p.is_list) { c.number(p.type); continue; }
                    int64_t n = c.integer(p.count_type);
                    if (n < 0) c.fail("negative list length " + std::to_string(n));
                    if (int(i) != index_prop) {
                        for (int64_t k = 0; k < n; ++k) c.number(p.type);
                        continue;
                    }
                    if (n < 3) c.fail("a face needs at least 3 vertices, got " + std::to_string(n));
                    uint32_t first = 0, prev = 0;
                    for (int64_t k = 0; k < n; ++k) {
                        int64_t idx = c.integer(p.type);
                        if (idx < 0 || size_t(idx) >= vertex_count)
                            c.fail("vertex index " + std::to_string(idx) + " out of range (the file has " +
                                   std::to_string(vertex_count) + " vertices)");
                        uint32_t u = uint32_t(idx);
                        if (k == 0) first = u;
                        else if (k >= 2) m.indices.insert(m.indices.end(), {first, prev, u});
                        prev = u;
                    }
                }
                c.end_element(e.props.size());
            }
        } else {
            ctx.index = 0;
            for (size_t k = 0; k < e.count; ++k) {  // an element we do not use
                ctx.index = k;
                for (const PlyProperty& p : e.props) {
                    int64_t n = p.is_list ? c.integer(p.count_type) : 1;
                    if (n < 0) c.fail("negative list length " + std::to_string(n));
                    for (int64_t j = 0; j < n; ++j) c.number(p.type);
                }
                c.end_element(e.props.size());
            }
        }
    }
    c.at_end();
}

size_t type_size(PlyType t) {
    switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
    }
    return 1;
}

// The declared counts must fit in the body: every element takes at least
// this many bytes there (ASCII: a digit and a separator per value; binary:
// each value's size, a list at least its count), so a 300-byte file cannot
// make the reader allocate for 4e8 vertices.
void check_counts(const Header& h, size_t body_bytes, const std::string& name) {
    double need = 0;
    for (const PlyElement& e : h.elements) {
        double per = 0;
        for (const PlyProperty& p : e.props)
            per += h.format == Format::Ascii ? 2.0 : double(type_size(p.is_list ? p.count_type : p.type));
        need += std::max(per, 1.0) * double(e.count);
        if (need > double(body_bytes) + 1)  // + 1: the last value needs no separator
            throw InputError(name + ": the header declares " + std::to_string(e.count) + " " + e.name + " element" +
                             (e.count == 1 ? "" : "s") + ", more than the " + std::to_string(body_bytes) +
                             " bytes after it can hold (a wrong count, or a truncated file)");
    }
}

}  // namespace

TriangleMesh parse_ply(std::string_view data, const std::string& name) {
    Header h = parse_header(data, name);
    size_t vertex_count = 0;
    bool has_vertex = false;
    for (auto& e : h.elements)
        if (e.name == "vertex") vertex_count = e.count, has_vertex = true;
    if (!has_vertex) throw InputError(name + ": PLY header declares no vertex element");
    check_counts(h, data.size() - h.body_offset, name);
    TriangleMesh m;
    Context ctx{name};
    if (h.format == Format::Ascii) {
        AsciiCursor c{data.data() + h.body_offset, data.data() + data.size(), h.body_line, ctx};
        read_body(c, h, m, vertex_count);
    } else {
        const auto* base = reinterpret_cast<const unsigned char*>(data.data());
        uint16_t probe = 1;
        bool little_host = *reinterpret_cast<unsigned char*>(&probe) == 1;
        BinaryCursor c{base + h.body_offset, base + data.size(), little_host != (h.format == Format::BinaryLE), ctx};
        read_body(c, h, m, vertex_count);
    }
    return m;
}

}  // namespace snowfx
