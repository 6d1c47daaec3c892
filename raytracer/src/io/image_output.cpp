#include "io/image_output.h"

#include "io/output_file.h"
#include "scene/errors.h"

#include <OpenImageIO/filesystem.h>

#include <memory>

namespace snowfx::io {

namespace {

// OIIO's IOProxy over an AtomicFile: positioned writes, any failure kept in the file.
class AtomicFileProxy : public OIIO::Filesystem::IOProxy {
public:
    AtomicFileProxy(AtomicFile& f) : IOProxy(f.path(), Write), file_(f) {}
    const char* proxytype() const override { return "snowfx_atomic"; }
    size_t write(const void* buf, size_t size) override {
        const size_t n = pwrite(buf, size, m_pos);
        m_pos += int64_t(n);
        return n;
    }
    size_t pwrite(const void* buf, size_t size, int64_t offset) override {
        file_.write_at(buf, size, uint64_t(offset));
        return file_.failed() ? 0 : size;
    }
    size_t read(void*, size_t) override { return 0; }
    size_t pread(void*, size_t, int64_t) override { return 0; }
    size_t size() const override { return size_t(file_.size()); }

private:
    AtomicFile& file_;
};

}  // namespace

void write_image_atomic(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* pixels,
                        const std::string& format) {
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(format.empty() ? path : format);
    if (!out) throw OutputError(path + ": no image writer for this format: " + OIIO::geterror());
    if (!out->supports("ioproxy")) throw OutputError(path + ": the " + out->format_name() + " writer cannot write safely");
    AtomicFile file(path);
    AtomicFileProxy proxy(file);
    // A writer's error after a failed write is about that write: report the errno.
    auto fail = [&](const std::string& writer_error) {
        out.reset();
        if (file.failed()) file.commit();  // throws "cannot write: <strerror>"
        throw OutputError(path + ": cannot write: " + writer_error);
    };
    if (!out->set_ioproxy(&proxy) || !out->open(path, spec) || !out->write_image(type, pixels)) fail(out->geterror());
    if (!out->close()) fail(out->geterror());
    out.reset();
    file.commit();
}

}  // namespace snowfx::io
