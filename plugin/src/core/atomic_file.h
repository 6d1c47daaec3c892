// A file the plugin writes (the mold's vdb_path) goes to a temporary file
// beside the target through a std::ostream whose every write is checked;
// commit() fsyncs, closes and renames it over the target only when all of
// it reached the disk. A full disk or a read-only folder throws WriteError
// and leaves no file under the final name. Only a regular file is replaced
// (a device node, FIFO, directory or link at the target is refused).
// The host's io/output_file.h does the same for the renderer's outputs
// (plugin/ and raytracer/ share no code).
#pragma once

#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

namespace snowfx::plugin::core {

struct WriteError : std::runtime_error { using std::runtime_error::runtime_error; };

class AtomicFile {
public:
    explicit AtomicFile(const std::string& path);  // throws WriteError
    ~AtomicFile();                                 // removes the temporary file unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    std::ostream& stream();
    void commit();  // throws WriteError "PATH: cannot write: <reason>"

private:
    struct Buffer;
    std::string path_, temp_;
    std::unique_ptr<Buffer> buffer_;
    std::unique_ptr<std::ostream> stream_;
    bool committed_ = false;
};

}  // namespace snowfx::plugin::core
