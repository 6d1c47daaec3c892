/* LD_PRELOAD shim: a full disk without a filesystem. Writes to files under
 * $SNOWFX_FULL_DIR succeed for the first $SNOWFX_FULL_BYTES bytes in all,
 * then fail with ENOSPC, as on a full filesystem. The reliability tests use
 * it where no small tmpfs can be mounted (no root, no user namespaces).
 * It sees write/pwrite/writev through the PLT: our writers (io/output_file,
 * plugin core/atomic_file) call those directly. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static atomic_llong budget = -2; /* -2: not read yet */

static int under_full_dir(int fd) {
    const char *dir = getenv("SNOWFX_FULL_DIR");
    if (!dir || !*dir) return 0;
    char link[64], path[4096];
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    ssize_t n = readlink(link, path, sizeof path - 1);
    if (n <= 0) return 0;
    path[n] = 0;
    return strncmp(path, dir, strlen(dir)) == 0;
}

/* How many of `count` bytes may be written to fd (-1: none, errno ENOSPC). */
static ssize_t allowed(int fd, size_t count) {
    if (!under_full_dir(fd)) return (ssize_t)count;
    long long expected = -2;
    if (atomic_load(&budget) == -2) {
        const char *b = getenv("SNOWFX_FULL_BYTES");
        atomic_compare_exchange_strong(&budget, &expected, b ? atoll(b) : 0);
    }
    for (;;) {
        long long left = atomic_load(&budget);
        if (left <= 0 && count > 0) {
            errno = ENOSPC;
            return -1;
        }
        long long take = (long long)count < left ? (long long)count : left;
        if (atomic_compare_exchange_weak(&budget, &left, left - take)) return (ssize_t)take;
    }
}

ssize_t write(int fd, const void *buf, size_t count) {
    static ssize_t (*real)(int, const void *, size_t);
    if (!real) real = (ssize_t(*)(int, const void *, size_t))dlsym(RTLD_NEXT, "write");
    ssize_t n = allowed(fd, count);
    return n < 0 ? -1 : real(fd, buf, (size_t)n);
}

ssize_t pwrite(int fd, const void *buf, size_t count, off_t off) {
    static ssize_t (*real)(int, const void *, size_t, off_t);
    if (!real) real = (ssize_t(*)(int, const void *, size_t, off_t))dlsym(RTLD_NEXT, "pwrite");
    ssize_t n = allowed(fd, count);
    return n < 0 ? -1 : real(fd, buf, (size_t)n, off);
}

ssize_t pwrite64(int fd, const void *buf, size_t count, off_t off) {
    static ssize_t (*real)(int, const void *, size_t, off_t);
    if (!real) real = (ssize_t(*)(int, const void *, size_t, off_t))dlsym(RTLD_NEXT, "pwrite64");
    ssize_t n = allowed(fd, count);
    return n < 0 ? -1 : real(fd, buf, (size_t)n, off);
}

ssize_t writev(int fd, const struct iovec *iov, int iovcnt) {
    static ssize_t (*real)(int, const struct iovec *, int);
    if (!real) real = (ssize_t(*)(int, const struct iovec *, int))dlsym(RTLD_NEXT, "writev");
    if (!under_full_dir(fd)) return real(fd, iov, iovcnt);
    size_t total = 0;
    for (int i = 0; i < iovcnt; ++i) total += iov[i].iov_len;
    ssize_t n = allowed(fd, total);
    if (n < 0) return -1;
    /* Write the allowed prefix only. */
    ssize_t done = 0;
    for (int i = 0; i < iovcnt && done < n; ++i) {
        size_t part = iov[i].iov_len < (size_t)(n - done) ? iov[i].iov_len : (size_t)(n - done);
        static ssize_t (*real_write)(int, const void *, size_t);
        if (!real_write) real_write = (ssize_t(*)(int, const void *, size_t))dlsym(RTLD_NEXT, "write");
        ssize_t w = real_write(fd, iov[i].iov_base, part);
        if (w < 0) return done ? done : -1;
        done += w;
    }
    return done;
}
