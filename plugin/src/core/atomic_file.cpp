#include "core/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <streambuf>
#include <sys/stat.h>
#include <unistd.h>

namespace snowfx::plugin::core {

// A write-only stream buffer over a descriptor that remembers the first error.
struct AtomicFile::Buffer : std::streambuf {
    int fd = -1;
    int error = 0;
    char buf[1 << 16];
    Buffer() { setp(buf, buf + sizeof buf); }
    bool flush_buffer() {
        const char* p = pbase();
        size_t n = size_t(pptr() - pbase());
        while (n > 0 && !error) {
            const ssize_t w = ::write(fd, p, n);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) error = w < 0 ? errno : ENOSPC;
            else p += w, n -= size_t(w);
        }
        setp(buf, buf + sizeof buf);
        return !error;
    }
    int_type overflow(int_type c) override {
        if (!flush_buffer()) return traits_type::eof();
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
        }
        return traits_type::not_eof(c);
    }
    int sync() override { return flush_buffer() ? 0 : -1; }
};

namespace {

std::string temp_name(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path p(path);
    return (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                               std::to_string(counter++)))
        .string();
}

void check_target(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw WriteError(path + ": exists and is not a regular file (" +
                         std::string(S_ISDIR(st.st_mode) ? "a directory" : S_ISLNK(st.st_mode) ? "a symbolic link"
                                                                         : "a device, FIFO or socket") +
                         "): not replaced");
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path), temp_(temp_name(path)), buffer_(new Buffer) {
    check_target(path_);
    buffer_->fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (buffer_->fd < 0) throw WriteError(path_ + ": cannot write: " + std::strerror(errno));
    stream_ = std::make_unique<std::ostream>(buffer_.get());
}

AtomicFile::~AtomicFile() {
    if (buffer_->fd >= 0) ::close(buffer_->fd);
    if (!committed_) ::unlink(temp_.c_str());
}

std::ostream& AtomicFile::stream() { return *stream_; }

void AtomicFile::commit() {
    auto fail = [&](int err, const char* step) {
        if (buffer_->fd >= 0) ::close(buffer_->fd);
        buffer_->fd = -1;
        ::unlink(temp_.c_str());
        throw WriteError(path_ + ": cannot write: " + std::strerror(err) + step);
    };
    stream_->flush();
    if (buffer_->error) fail(buffer_->error, "");
    if (!*stream_) fail(EIO, " (stream)");
    if (::fsync(buffer_->fd) != 0 && errno != EINVAL && errno != EROFS) fail(errno, " (fsync)");
    const int fd = buffer_->fd;
    buffer_->fd = -1;
    if (::close(fd) != 0) fail(errno, " (close)");
    check_target(path_);
    if (::rename(temp_.c_str(), path_.c_str()) != 0) fail(errno, " (rename)");
    committed_ = true;
    std::string dir = std::filesystem::path(path_).parent_path().string();
    const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) ::fsync(dfd), ::close(dfd);  // the rename's durability: best effort
}

}  // namespace snowfx::plugin::core
