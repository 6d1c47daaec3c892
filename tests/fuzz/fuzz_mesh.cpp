// Fuzz targets: the PLY (ASCII, binary both endians) and OBJ readers
// (FUZZ_PLY / FUZZ_OBJ pick one), as `snowfx render` reads a mesh file. A
// mesh they accept must be consistent: every index inside the vertices,
// every attribute one value per vertex.
#include "fuzz_target.h"

#include "scene/mesh_io.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    snowfx::TriangleMesh m;
    try {
#if defined(FUZZ_PLY)
        m = snowfx::parse_ply(bytes, "fuzz.ply");
#else
        m = snowfx::parse_obj(bytes, "fuzz.obj");
#endif
    } catch (const snowfx::InputError&) {
        return 0;
    }
    const size_t n = m.positions.size();
    if (m.indices.size() % 3 != 0) std::abort();
    for (uint32_t i : m.indices)
        if (i >= n) std::abort();
    if (!m.normals.empty() && m.normals.size() != n) std::abort();
    if (!m.uvs.empty() && m.uvs.size() != n) std::abort();
    for (const auto& a : m.attributes)
        if (a.data.size() != n * a.components) std::abort();
    return 0;
}

const std::vector<std::string>& fuzz_dictionary() {
#if defined(FUZZ_PLY)
    static const std::vector<std::string> d = {
        "ply\n", "format ascii 1.0\n", "format binary_little_endian 1.0\n", "format binary_big_endian 1.0\n",
        "element vertex ", "element face ", "element edge ", "property float x\n", "property float y\n",
        "property float z\n", "property uchar red\n", "property double nx\n", "property float u\n",
        "property list uchar int vertex_indices\n", "property list int int vertex_index\n",
        "property list uint8 float junk\n", "end_header\n", "comment x\n", "4294967295", "4294967296",
        "18446744073709551615", "-1", "1e400", "nan", "inf", "0", "3 0 1 2\n", "255", "\r\n", "\n", " "};
#else
    static const std::vector<std::string> d = {"v ", "vn ", "vt ", "f ", "o ", "g ", "usemtl ", "# ", "\n", "\r\n", " ",
                                               "/", "//", "-1", "0", "1", "-2147483649", "9223372036854775808",
                                               "1e400", "nan", "inf", "1/1/1", "1//1", "f 1 2 3\n", "v 0 0 0\n"};
#endif
    return d;
}
