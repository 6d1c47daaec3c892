// Writing a level set to an OpenVDB file (Houdini, Blender, any VDB reader):
// one FloatGrid, class level set, written to a temporary file beside the
// target, checked and fsync'ed, then renamed (core/atomic_file.h), so a
// reader never sees a half-written file; a failure is SNOWFX_ERROR_OUTPUT.
#include "mold/vdb_grid.h"

#include "core/atomic_file.h"

#include <openvdb/io/Stream.h>

namespace snowfx::plugin::mold {

void write_vdb(const Sdf& sdf, const std::string& path, const std::string& grid_name, const std::string& param) {
    if (path.empty()) throw InvalidArgument(param + ": expected a file path, got an empty string");
    ensure_openvdb();
    openvdb::FloatGrid::Ptr grid = sdf.impl().grid->copy();  // shallow: shares the tree, own metadata
    grid->setName(grid_name);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setSaveFloatAsHalf(false);
    try {
        core::AtomicFile file(path);  // checked writes, fsync, rename: never a short file under `path`
        openvdb::io::Stream(file.stream()).write({grid});
        file.commit();
    } catch (const core::WriteError& e) {
        throw OutputFailed(param + ": " + e.what());
    } catch (const openvdb::Exception& e) {
        throw OutputFailed(param + ": cannot write '" + path + "': " + e.what());
    }
}

}  // namespace snowfx::plugin::mold
