// Outputs on a full disk, a read-only filesystem, or over something that is
// not a regular file (issue 27, "Data loss"): every writer either leaves a
// complete file under the final name or nothing (no truncated file, no
// temporary left behind), exits 4, and never replaces a device node, FIFO,
// directory or link. Writers: render (EXR + PNG preview), flake -o, the
// mold's vdb_path, compare --heatmap, generate --export.
#include "full_disk.h"

#include <functional>
#include <sys/sysmacros.h>

using namespace reliability;

namespace {

const std::string kFurnace = std::string(SNOWFX_SOURCE_DIR) + "/tests/data/furnace_sphere.json";

// A noisy 128x128 frame: its EXR is ~200 KB, its PNG ~10 KB.
std::vector<std::string> render_args(const std::string& out, int seed = 1) {
    return {"render", kFurnace, "-D", "render/width=128", "-D", "render/height=128", "-D", "render/spp=4",
            "--seed", std::to_string(seed), "--progress", "none", "-o", out};
}

std::string mold_scene(const std::string& dir, const std::string& vdb) {
    return write_scene(dir, R"("generators": [{"generator": "mold", "params": {"voxel_size": 0.02, "rays": 4,
        "sample_spacing": 0.1, "vdb_path": ")" + vdb + R"("}}])");
}

std::string cover_scene(const std::string& dir) {
    return write_scene(dir, R"("generators": [{"generator": "cover", "params": {"rays": 4, "sample_spacing": 0.05}}])");
}

// Two renders to compare (their heat map is ~11 KB).
std::pair<std::string, std::string> two_frames() {
    static const std::pair<std::string, std::string> f = [] {
        const std::string d = scratch("two_frames");
        EXPECT_EQ(snowfx(render_args(d + "/a.exr", 1)).code, 0);
        EXPECT_EQ(snowfx(render_args(d + "/b.exr", 2)).code, 0);
        return std::make_pair(d + "/a.exr", d + "/b.exr");
    }();
    return f;
}

struct Writer {
    std::string name;
    std::function<std::vector<std::string>(const std::string& dir)> args;  // writes into dir
    std::vector<std::string> outputs;                                      // file names it writes there
    size_t room;  // bytes the full disk holds: less than the outputs need
};

std::vector<Writer> writers() {
    return {
        {"render (PNG fails)", [](const std::string& d) { return render_args(d + "/f.exr"); }, {"f.exr", "f.png"}, 4096},
        {"render (EXR fails)", [](const std::string& d) { return render_args(d + "/f.exr"); }, {"f.exr"}, 64 * 1024},
        {"flake -o", [](const std::string& d) {
             return std::vector<std::string>{"flake", "--radius", "60", "--size", "256", "-o", d + "/flake.png"}; },
         {"flake.png"}, 8192},
        {"mold vdb_path", [](const std::string& d) {
             return std::vector<std::string>{"generate", mold_scene(scratch("mold_scene"), d + "/snow.vdb"), "--export",
                                             scratch("mold_export") + "/x.ply"}; },
         {"snow.vdb"}, 4096},
        {"compare --heatmap", [](const std::string& d) {
             auto [a, b] = two_frames();
             return std::vector<std::string>{"compare", a, b, "--heatmap", d + "/heat.png"}; },
         {"heat.png"}, 4096},
        {"generate --export", [](const std::string& d) {
             return std::vector<std::string>{"generate", cover_scene(scratch("cover_scene")), "--export", d + "/snow.ply"}; },
         {"snow.ply"}, 4096},
    };
}

void expect_nothing_partial(const FullDiskRun& r, const Writer& w, const std::string& how) {
    SCOPED_TRACE(w.name + " on a full disk (" + how + ")");
    EXPECT_EQ(r.result.code, 4) << r.result.describe();
    EXPECT_TRUE(contains(r.result.err, "No space left on device")) << r.result.err;
    for (const std::string& f : w.outputs) EXPECT_EQ(r.files.count(f), 0u) << f << " left under its final name";
    for (const std::string& f : r.files) EXPECT_NE(f[0], '.') << "temporary file left behind: " << f;
}

}  // namespace

// Each writer on a disk too small for it: exit 4, nothing truncated under
// the final name. The same command on a roomy disk succeeds (not vacuous).
TEST(OutputFailures, EveryWriterOnAFullDiskExits4AndLeavesNoTruncatedFile) {
    const FullDiskKind kind = full_disk_kind();
    std::printf("full disk by %s\n", kind_name(kind).c_str());
    for (const Writer& w : writers()) {
        const std::string dir = scratch("full_" + std::to_string(std::hash<std::string>()(w.name)));
        expect_nothing_partial(run_on_full_disk(dir, w.room, w.args(dir), kind), w, kind_name(kind));
        const FullDiskRun ok = run_on_full_disk(dir, 64 << 20, w.args(dir), kind);
        EXPECT_TRUE(ok.result.code == 0 || (w.name == "compare --heatmap" && ok.result.code == 1))
            << w.name << " on a roomy disk: " << ok.result.describe();
        for (const std::string& f : w.outputs) EXPECT_EQ(ok.files.count(f), 1u) << w.name << ": " << f << " not written";
    }
}

// The fallback itself (used where no tmpfs can be mounted) is tested too.
TEST(OutputFailures, TheInjectedFullDiskFallbackWorks) {
    for (const Writer& w : writers()) {
        if (w.name == "render (EXR fails)") continue;  // the shim's budget is not page-rounded: covered above
        const std::string dir = scratch("shim_" + std::to_string(std::hash<std::string>()(w.name)));
        expect_nothing_partial(run_on_full_disk(dir, w.room, w.args(dir), FullDiskKind::Shim), w, "shim");
    }
}

// A frame that failed to save is not there, so --skip-existing renders it
// on the next run (before: a truncated EXR was skipped forever).
TEST(OutputFailures, SkipExistingRendersAFrameAFullDiskLost) {
    const std::string dir = scratch("skip_after_full");
    const FullDiskRun full = run_on_full_disk(dir, 64 * 1024, render_args(dir + "/f.exr"), FullDiskKind::Shim);
    ASSERT_EQ(full.result.code, 4) << full.result.describe();
    std::vector<std::string> again = render_args(dir + "/f.exr");
    again.push_back("--skip-existing");
    const Result r = snowfx(again);
    EXPECT_EQ(r.code, 0) << r.describe();
    EXPECT_FALSE(contains(r.err, "skipped")) << r.err;
    EXPECT_TRUE(fs::file_size(dir + "/f.exr") > 100000) << "the frame was not rendered again";
}

// A read-only filesystem (tmpfs mounted ro, or a folder without write
// permission) and a target that is a directory: exit 4, as the README says.
TEST(OutputFailures, ReadOnlyFilesystemAndDirectoryTargetExit4) {
    const std::string dir = scratch("readonly");
    Result r;
    if (!unshare_prefix().empty()) {
        std::vector<std::string> argv = unshare_prefix();
        argv.insert(argv.end(), {"sh", "-c", "mount -t tmpfs -o ro,size=1m tmpfs \"$0\" || exit 99; exec \"$@\"", dir,
                                 snowfx_bin()});
        for (auto& a : render_args(dir + "/f.exr")) argv.push_back(a);
        r = run_argv(argv);
        EXPECT_TRUE(contains(r.err, "Read-only file system")) << r.err;
    } else {
        ASSERT_NE(geteuid(), 0u) << "root without mount namespaces: no way to make a read-only folder";
        fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
        r = snowfx(render_args(dir + "/f.exr"));
        fs::permissions(dir, fs::perms::owner_all);
    }
    EXPECT_EQ(r.code, 4) << r.describe();

    const std::string d2 = scratch("dir_target");
    fs::create_directories(d2 + "/f.exr");
    const Result rd = snowfx(render_args(d2 + "/f.exr"));
    EXPECT_EQ(rd.code, 4) << rd.describe();
    EXPECT_TRUE(contains(rd.err, "is a directory")) << rd.err;
    EXPECT_TRUE(fs::is_directory(d2 + "/f.exr"));
}

// Nodes that are not regular files are refused, never replaced: a device
// node (made with mknod where allowed; as root against /dev/full rename()
// would have deleted the device), a FIFO, a symbolic link, a directory.
TEST(OutputFailures, OnlyRegularFilesAreReplaced) {
    struct Node {
        std::string kind;
        std::function<bool(const std::string&)> make;   // false: cannot be made here
        std::function<bool(const std::string&)> still;  // the node is unchanged
    };
    const std::string elsewhere = scratch("link_target") + "/kept.txt";
    const std::vector<Node> nodes = {
        {"character device", [](const std::string& p) { return ::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0; },
         [](const std::string& p) { struct stat st{}; return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode); }},
        {"FIFO", [](const std::string& p) { return ::mkfifo(p.c_str(), 0666) == 0; },
         [](const std::string& p) { return fs::is_fifo(fs::symlink_status(p)); }},
        {"symbolic link", [&](const std::string& p) { write_text(elsewhere, "kept"); fs::create_symlink(elsewhere, p); return true; },
         [&](const std::string& p) { return fs::is_symlink(fs::symlink_status(p)) && slurp(elsewhere) == "kept"; }},
        {"directory", [](const std::string& p) { return fs::create_directory(p); },
         [](const std::string& p) { return fs::is_directory(fs::symlink_status(p)); }},
    };
    int made = 0;
    for (const Node& n : nodes) {
        for (const Writer& w : writers()) {
            if (w.name == "render (EXR fails)") continue;
            for (const std::string& target : w.outputs) {
                SCOPED_TRACE(w.name + ": " + target + " is a " + n.kind);
                const std::string dir = scratch("node");
                if (!n.make(dir + "/" + target)) {
                    EXPECT_EQ(n.kind, "character device") << "could not make the node";
                    continue;
                }
                ++made;
                const Result r = snowfx(w.args(dir), within(60));
                EXPECT_EQ(r.code, 4) << r.describe();
                EXPECT_TRUE(contains(r.err, "not replaced")) << r.err;
                EXPECT_TRUE(n.still(dir + "/" + target)) << "the " << n.kind << " was replaced";
            }
        }
    }
    EXPECT_GE(made, 3 * 6);  // FIFO, link and directory at least, for every output
}
