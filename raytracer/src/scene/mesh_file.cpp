#include "scene/mesh_io.h"

#include "io/input_file.h"
#include "io/output_file.h"

#include <filesystem>

namespace snowfx {

namespace {
std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}
}  // namespace

std::string read_file_bytes(const std::string& path) { return io::read_regular_file(path, "file"); }

void write_file_atomic(const std::string& path, std::string_view bytes) { io::write_file_atomic(path, bytes); }

TriangleMesh read_mesh(const std::string& path) {
    std::string ext = lower_extension(path);
    if (ext != ".ply" && ext != ".obj") throw InputError(path + ": unknown mesh format (expected .ply or .obj)");
    std::string bytes = io::read_regular_file(path, "mesh file");
    TriangleMesh m = ext == ".ply" ? parse_ply(bytes, path) : parse_obj(bytes, path);
    if (m.name.empty()) m.name = std::filesystem::path(path).stem().string();
    return m;
}

void write_mesh(const TriangleMesh& mesh, const std::string& path) {
    std::string ext = lower_extension(path);
    if (ext == ".ply") write_file_atomic(path, format_ply_binary(mesh));
    else if (ext == ".obj") write_file_atomic(path, format_obj(mesh));
    else throw OutputError(path + ": unknown mesh format (expected .ply or .obj)");
}

}  // namespace snowfx
