#include "io/input_file.h"

#include "scene/errors.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace snowfx::io {

namespace {

std::string kind_of(const struct stat& st) {
    if (S_ISREG(st.st_mode)) return "";
    if (S_ISDIR(st.st_mode)) return "a directory";
    if (S_ISFIFO(st.st_mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(st.st_mode)) return "a character device";
    if (S_ISBLK(st.st_mode)) return "a block device";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return "not a regular file";
}

[[noreturn]] void refuse(const std::string& path, const std::string& what, const std::string& kind) {
    if (kind == "missing") throw InputError(path + ": no such " + what);
    throw InputError(path + ": expected a regular " + what + ", got " + kind + " (not read)");
}

}  // namespace

std::string file_kind(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return errno == ENOENT || errno == ENOTDIR ? "missing" : std::strerror(errno);
    return kind_of(st);
}

void require_regular_file(const std::string& path, const std::string& what) {
    const std::string kind = file_kind(path);
    if (!kind.empty()) refuse(path, what, kind);
}

uint64_t regular_file_size(const std::string& path, const std::string& what) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) refuse(path, what, errno == ENOENT ? "missing" : std::strerror(errno));
    if (!S_ISREG(st.st_mode)) refuse(path, what, kind_of(st));
    return uint64_t(st.st_size);
}

std::string read_regular_file(const std::string& path, const std::string& what) {
    // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) refuse(path, what, "missing");
        throw InputError(path + ": cannot open: " + std::strerror(errno));
    }
    struct stat st {};
    const bool stat_ok = ::fstat(fd, &st) == 0;
    if (!stat_ok || !S_ISREG(st.st_mode)) {
        const std::string kind = stat_ok ? kind_of(st) : std::strerror(errno);
        ::close(fd);
        refuse(path, what, kind);
    }
    std::string bytes;
    bytes.resize(size_t(st.st_size));
    size_t got = 0;
    while (got < bytes.size()) {
        const ssize_t n = ::read(fd, &bytes[got], bytes.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += size_t(n);
    }
    const int err = errno;
    ::close(fd);
    if (got != bytes.size())  // shrank while read, or an I/O error
        throw InputError(path + ": read error after " + std::to_string(got) + " of " + std::to_string(bytes.size()) +
                         " bytes" + (err ? std::string(": ") + std::strerror(err) : std::string()));
    return bytes;
}

}  // namespace snowfx::io
