#include "scene/mesh_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>

namespace snowfx {

namespace {
std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}
}  // namespace

std::string read_file_bytes(const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno));
    std::string bytes;
    char buf[1 << 16];
    if (std::fseek(f, 0, SEEK_END) == 0) {
        long size = std::ftell(f);
        if (size > 0) bytes.reserve(size_t(size));
        std::fseek(f, 0, SEEK_SET);
    }
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, n);
    bool failed = std::ferror(f);
    std::fclose(f);
    if (failed) throw InputError(path + ": read error");
    return bytes;
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
    std::string tmp = path + ".tmp" + std::to_string(::getpid());
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw OutputError(path + ": cannot write: " + std::strerror(errno));
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = (std::fclose(f) == 0) && ok;
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        throw OutputError(path + ": cannot write: " + why);
    }
}

TriangleMesh read_mesh(const std::string& path) {
    std::string ext = lower_extension(path);
    if (ext != ".ply" && ext != ".obj") throw InputError(path + ": unknown mesh format (expected .ply or .obj)");
    std::string bytes = read_file_bytes(path);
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
