// Every output snowfx writes (frames, previews, checkpoints, heat maps,
// flake images, meshes, job scripts, cache entries) goes through
// AtomicFile: the bytes go to a temporary file beside the target, each
// write is checked, the data is fsync'ed, the descriptor's close checked,
// and only then is it renamed over the target (and the folder fsync'ed, so
// the rename survives a crash). A full disk, a read-only filesystem or an
// I/O error therefore leaves no file under the final name, never a
// truncated one, and throws OutputError (exit code 4).
//
// Only a regular file is ever replaced: a target that is a directory, a
// device node, a FIFO, a socket or a symbolic link is refused (rename()
// would silently replace the node itself, e.g. /dev/full, with a file).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace snowfx::io {

// Throws OutputError unless `path` is absent or a regular file.
void check_output_target(const std::string& path);

class AtomicFile {
public:
    // Checks the target and creates the temporary file (O_EXCL, so a link
    // planted at the temporary name is never followed). Throws OutputError.
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();  // removes the temporary file unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Appends / writes at `offset`. A failure is remembered (the first one),
    // not thrown: writers in libraries (OIIO, OpenEXR) may ignore a short
    // write, commit() never does.
    void write(const void* data, size_t size);
    void write_at(const void* data, size_t size, uint64_t offset);
    bool failed() const { return error_ != 0; }
    uint64_t size() const { return size_; }  // bytes written so far (largest end)
    const std::string& path() const { return path_; }

    // fsync, close, rename over the target, fsync the folder. Throws
    // OutputError "PATH: cannot write: No space left on device" on the first
    // failure of any step (or of any earlier write); the temporary is removed.
    void commit();

private:
    [[noreturn]] void fail(const std::string& step, int err);
    std::string path_, temp_;
    int fd_ = -1;
    int error_ = 0;
    std::string error_step_;
    uint64_t pos_ = 0, size_ = 0;
    bool committed_ = false;
};

// The whole file at once.
void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace snowfx::io
