// Triangle mesh files: PLY (ASCII, binary little- and big-endian) and
// Wavefront OBJ. Import triangulates polygons as fans and keeps every
// per-vertex PLY property: x y z, nx ny nz, u v (or s t, texture_u
// texture_v), red green blue -> the 3-component "color" attribute (uchar
// values scaled to [0, 1]), any other scalar -> a 1-component attribute of
// the same name. Export: binary little-endian PLY with every attribute
// (1 component: NAME; "color": red green blue; k components: NAME_0..),
// OBJ with positions, normals and uvs (OBJ has no attributes).
//
// Bad files throw InputError naming the file and what is wrong (with the
// line for text formats): wrong header, truncated data, NaN or infinite
// coordinates, vertex indices out of range, faces with < 3 vertices.
// Writes go to a temporary file that is renamed when complete.
#pragma once

#include "scene/errors.h"
#include "scene/geometry.h"

#include <string>
#include <string_view>

namespace snowfx {

TriangleMesh read_mesh(const std::string& path);  // by extension (.ply, .obj)
void write_mesh(const TriangleMesh& mesh, const std::string& path);

// `name` is only used in messages.
TriangleMesh parse_ply(std::string_view data, const std::string& name);
TriangleMesh parse_obj(std::string_view data, const std::string& name);
std::string format_ply_binary(const TriangleMesh& mesh);
std::string format_obj(const TriangleMesh& mesh);

// Whole-file helpers shared by the formats.
std::string read_file_bytes(const std::string& path);
void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace snowfx
