#include "io/output_file.h"

#include "scene/errors.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>

namespace snowfx::io {

namespace {

std::string temp_path_for(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path p(path);
    const std::string name = "." + p.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                             std::to_string(counter++) + p.extension().string();
    return (p.parent_path() / name).string();
}

std::string node_kind(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISLNK(m)) return "a symbolic link";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a FIFO (named pipe)";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

void fsync_folder(const std::string& path) {
    std::string dir = std::filesystem::path(path).parent_path().string();
    if (dir.empty()) dir = ".";
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // the rename is done; durability of the folder entry is best effort
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

void check_output_target(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return;  // absent (or unreachable: creating the temp file says why)
    if (!S_ISREG(st.st_mode))
        throw OutputError(path + ": exists and is " + node_kind(st.st_mode) +
                          ": not replaced (only a regular file is overwritten)");
}

AtomicFile::AtomicFile(const std::string& path) : path_(path), temp_(temp_path_for(path)) {
    if (path.empty()) throw OutputError("empty output path");
    check_output_target(path_);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0) throw OutputError(path_ + ": cannot write: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::write(const void* data, size_t size) {
    write_at(data, size, pos_);
    pos_ += size;
}

void AtomicFile::write_at(const void* data, size_t size, uint64_t offset) {
    if (error_) return;
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::pwrite(fd_, p, size, off_t(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            error_ = n < 0 ? errno : ENOSPC;  // a 0-byte write of a non-empty buffer: no room
            error_step_ = "write";
            return;
        }
        p += n, size -= size_t(n), offset += uint64_t(n);
        if (offset > size_) size_ = offset;
    }
}

void AtomicFile::fail(const std::string& step, int err) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    ::unlink(temp_.c_str());
    throw OutputError(path_ + ": cannot write: " + std::strerror(err) + (step == "write" ? "" : " (" + step + ")"));
}

void AtomicFile::commit() {
    if (committed_ || fd_ < 0) throw OutputError(path_ + ": internal error: committed twice");
    if (error_) fail(error_step_, error_);
    // fsync: a filesystem that defers allocation (or NFS) reports ENOSPC/EIO here, not at write.
    if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail("fsync", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(temp_.c_str());
        throw OutputError(path_ + ": cannot write: " + std::strerror(err) + " (close)");
    }
    check_output_target(path_);  // again: something may have appeared there meanwhile
    if (::rename(temp_.c_str(), path_.c_str()) != 0) {
        const int err = errno;
        ::unlink(temp_.c_str());
        throw OutputError(path_ + ": cannot write: " + std::strerror(err) + " (rename)");
    }
    committed_ = true;
    fsync_folder(path_);
}

void write_file_atomic(const std::string& path, std::string_view bytes) {
    AtomicFile f(path);
    f.write(bytes.data(), bytes.size());
    f.commit();
}

}  // namespace snowfx::io
