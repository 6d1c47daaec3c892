// Writing a level set to an OpenVDB file (Houdini, Blender, any VDB reader):
// one FloatGrid, class level set, written to a temporary file beside the
// target and renamed, so a reader never sees a half-written file.
#include "mold/vdb_grid.h"

#include <openvdb/io/File.h>

#include <cstdio>
#include <system_error>

namespace snowfx::plugin::mold {

void write_vdb(const Sdf& sdf, const std::string& path, const std::string& grid_name, const std::string& param) {
    if (path.empty()) throw InvalidArgument(param + ": expected a file path, got an empty string");
    ensure_openvdb();
    openvdb::FloatGrid::Ptr grid = sdf.impl().grid->copy();  // shallow: shares the tree, own metadata
    grid->setName(grid_name);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setSaveFloatAsHalf(false);
    const std::string tmp = path + ".tmp";
    try {
        openvdb::io::File file(tmp);
        file.write({grid});
        file.close();
    } catch (const openvdb::Exception& e) {
        std::remove(tmp.c_str());
        throw InvalidArgument(param + ": cannot write '" + path + "': " + e.what());
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::error_code(errno, std::generic_category()).message();
        std::remove(tmp.c_str());
        throw InvalidArgument(param + ": cannot rename '" + tmp + "' to '" + path + "': " + why);
    }
}

}  // namespace snowfx::plugin::mold
