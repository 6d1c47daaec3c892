#include "host/library_file.h"

#include "host/plugin_host.h"

#include <cerrno>
#include <cstring>
#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace snowfx::host {

namespace {

#if defined(__x86_64__)
constexpr uint16_t kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr uint16_t kMachine = EM_AARCH64;
#else
#error "check_shared_library: unknown machine"
#endif

struct Fd {
    int fd;
    ~Fd() { if (fd >= 0) ::close(fd); }
};

}  // namespace

void check_shared_library(const std::string& path) {
    auto fail = [&](const std::string& why) -> void {
        throw PluginError(path + ": not a loadable plugin: " + why);
    };
    Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};  // a FIFO must not block us
    if (f.fd < 0) throw PluginError("cannot load plugin " + path + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode)) fail("not a regular file");
    const uint64_t size = uint64_t(st.st_size);
    auto read_at = [&](void* dst, size_t n, uint64_t off, const char* what) {
        if (off > size || n > size - off) fail(std::string(what) + " lies past the end of the file (" +
                                               std::to_string(size) + " bytes): truncated?");
        if (::pread(f.fd, dst, n, off_t(off)) != ssize_t(n)) fail(std::string("cannot read its ") + what);
    };
    Elf64_Ehdr eh{};
    read_at(&eh, sizeof eh, 0, "ELF header");
    if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) fail("not an ELF file");
    if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_machine != kMachine)
        fail("an ELF file for another machine");
    if (eh.e_type != ET_DYN) fail("not a shared library");
    if (eh.e_phentsize != sizeof(Elf64_Phdr) || eh.e_phnum == 0) fail("bad program header table");
    std::vector<Elf64_Phdr> ph(eh.e_phnum);
    read_at(ph.data(), ph.size() * sizeof(Elf64_Phdr), eh.e_phoff, "program header table");
    for (const Elf64_Phdr& p : ph)
        if (p.p_type == PT_LOAD || p.p_type == PT_DYNAMIC)
            if (p.p_offset > size || p.p_filesz > size - p.p_offset)
                fail("a segment ends at byte " + std::to_string(p.p_offset + p.p_filesz) + " of a " +
                     std::to_string(size) + "-byte file: truncated?");
    if (eh.e_shnum > 0 && (eh.e_shoff > size || uint64_t(eh.e_shnum) * eh.e_shentsize > size - eh.e_shoff))
        fail("its section table lies past the end of the file (" + std::to_string(size) + " bytes): truncated?");
}

}  // namespace snowfx::host
