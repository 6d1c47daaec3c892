// A full disk for the output tests: a small tmpfs mounted in a private mount
// namespace (unshare -m as root, unshare -rm in a user namespace) when the
// machine allows it, else the LD_PRELOAD shim (enospc_shim.c) that fails
// writes under a folder after a byte budget. Either way the command runs
// against a folder where writes stop with ENOSPC after `bytes`; what is in
// the folder afterwards is listed (the tmpfs vanishes with its namespace).
#pragma once

#include "harness.h"

#include <cstdlib>
#include <set>

namespace reliability {

enum class FullDiskKind { Tmpfs, Shim };

inline std::vector<std::string> unshare_prefix() {
    static const std::vector<std::string> prefix = [] {
        for (std::vector<std::string> p : {std::vector<std::string>{"unshare", "-m"}, {"unshare", "-rm"}}) {
            const std::string dir = scratch("tmpfs_probe");
            std::vector<std::string> argv = p;
            argv.insert(argv.end(), {"sh", "-c", "mount -t tmpfs -o size=64k tmpfs \"$0\"", dir});
            if (run_argv(argv, within(10)).code == 0) return p;
        }
        return std::vector<std::string>{};
    }();
    return prefix;
}

inline FullDiskKind full_disk_kind() { return unshare_prefix().empty() ? FullDiskKind::Shim : FullDiskKind::Tmpfs; }

struct FullDiskRun {
    Result result;
    std::set<std::string> files;  // left in the folder (names)
};

// Runs snowfx ARGS with `dir` holding at most `bytes` (rounded up to pages
// for a tmpfs). `kind` forces the shim (to test the fallback itself).
inline FullDiskRun run_on_full_disk(const std::string& dir, size_t bytes, const std::vector<std::string>& args,
                                    FullDiskKind kind = full_disk_kind(), RunOptions o = {}) {
    FullDiskRun r;
    fs::create_directories(dir);
    o.env.emplace("SNOWFX_CACHE", "off");
    if (kind == FullDiskKind::Tmpfs) {
        std::vector<std::string> argv = unshare_prefix();
        const std::string script =
            "mount -t tmpfs -o size=" + std::to_string(bytes) + " tmpfs \"$0\" || exit 99; \"$@\"; rc=$?; "
            "echo @@files >&2; ls -A \"$0\" >&2; exit $rc";
        argv.insert(argv.end(), {"sh", "-c", script, dir, snowfx_bin()});
        argv.insert(argv.end(), args.begin(), args.end());
        r.result = run_argv(argv, o);
        const size_t at = r.result.err.find("@@files\n");
        if (at != std::string::npos) {
            std::string list = r.result.err.substr(at + 8), name;
            r.result.err.resize(at);
            for (char c : list) {
                if (c == '\n') {
                    if (!name.empty()) r.files.insert(name);
                    name.clear();
                } else {
                    name += c;
                }
            }
        }
    } else {
        o.env["LD_PRELOAD"] = SNOWFX_ENOSPC_SHIM;
        o.env["SNOWFX_FULL_DIR"] = fs::canonical(dir).string();
        o.env["SNOWFX_FULL_BYTES"] = std::to_string(bytes);
        // The shim comes before ASan's runtime. Keep the sanitizer run's own
        // options (detect_leaks=0 among them): without them LeakSanitizer's
        // exit-time scan ran, and its tracer thread crashed now and then.
        const char* asan = std::getenv("ASAN_OPTIONS");
        o.env["ASAN_OPTIONS"] = std::string(asan && *asan ? std::string(asan) + ":" : "") + "verify_asan_link_order=0";
        r.result = snowfx(args, o);
        for (auto& e : fs::directory_iterator(dir)) r.files.insert(e.path().filename().string());
    }
    return r;
}

inline std::string kind_name(FullDiskKind k) { return k == FullDiskKind::Tmpfs ? "tmpfs" : "LD_PRELOAD shim"; }

}  // namespace reliability
