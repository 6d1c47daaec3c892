// Inputs that are not what they claim (issue 27, "Crashes and hangs",
// "Memory bounded", "Exit codes"): a FIFO, a link to /dev/zero or a
// directory where a scene, mesh, texture or environment map is expected;
// PLY headers that declare more data than the file holds; ASCII PLY bodies
// with more faces than declared, an extra value, trailing garbage; numbers
// no double holds. Each is one line naming the file, exit 3, at once.
#include "harness.h"

using namespace reliability;

namespace {

std::string mesh_object(const std::string& file) {
    return R"({"type": "mesh", "name": "m", "material": "ground", "file": ")" + file + R"("})";
}

Result render_scene(const std::string& scene, double timeout = 30) {
    return snowfx({"render", scene, "--progress", "none"}, within(timeout));
}

void expect_input_error(const Result& r, const std::string& needle, double max_seconds = 10) {
    EXPECT_FALSE(r.timed_out) << "hung: " << r.describe();
    EXPECT_EQ(r.code, 3) << r.describe();
    EXPECT_TRUE(contains(r.err, needle)) << "expected \"" << needle << "\" in: " << r.err;
    EXPECT_LT(r.seconds, max_seconds) << r.describe();
}

std::string ply(const std::string& header_counts, const std::string& body, bool binary = false) {
    return "ply\nformat " + std::string(binary ? "binary_little_endian" : "ascii") + " 1.0\n" + header_counts +
           "end_header\n" + body;
}

}  // namespace

// Not regular files: every input the scene names, and the scene itself.
TEST(HostileInputs, NonRegularFilesAreRefusedWithoutWaitingOnThem) {
    const std::string dir = scratch("nonregular");
    ASSERT_EQ(::mkfifo((dir + "/fifo.ply").c_str(), 0666), 0);
    ASSERT_EQ(::mkfifo((dir + "/fifo.png").c_str(), 0666), 0);
    ASSERT_EQ(::mkfifo((dir + "/fifo.json").c_str(), 0666), 0);
    fs::create_symlink("/dev/zero", dir + "/zero.ply");
    fs::create_symlink("/dev/zero", dir + "/zero.png");
    fs::create_symlink("/dev/zero", dir + "/zero.exr");
    fs::create_directories(dir + "/folder.ply");
    fs::create_directories(dir + "/folder.json");
    struct Case { std::string what, scene_extra, objects, needle; };
    const std::string tex = R"("materials": {"ground": {"type": "diffuse", "color": {"image": ")";
    auto textured = [&](const std::string& f) {
        std::string s = scene_text();
        const size_t at = s.find("\"ground\": {\"type\": \"diffuse\", \"color\": 0.5}");
        return s.replace(at, std::string("\"ground\": {\"type\": \"diffuse\", \"color\": 0.5}").size(),
                         "\"ground\": {\"type\": \"diffuse\", \"color\": {\"image\": \"" + f + "\"}}");
    };
    auto environment = [&](const std::string& f) {
        std::string s = scene_text();
        const std::string sky = R"({"type": "sky", "radiance": [1, 1, 1]})";
        return s.replace(s.find(sky), sky.size(), R"({"type": "environment", "file": ")" + f + R"("})");
    };
    const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
        {"FIFO mesh", scene_text("", mesh_object("fifo.ply")), "/objects/0/file: expected a regular mesh file, got a FIFO"},
        {"/dev/zero mesh", scene_text("", mesh_object("zero.ply")), "/objects/0/file: expected a regular mesh file, got a character device"},
        {"directory mesh", scene_text("", mesh_object("folder.ply")), "/objects/0/file: expected a regular mesh file, got a directory"},
        {"FIFO texture", textured("fifo.png"), "/materials/ground/color/image: expected a regular image, got a FIFO"},
        {"/dev/zero texture", textured("zero.png"), "/materials/ground/color/image: expected a regular image, got a character device"},
        {"/dev/zero environment", environment("zero.exr"), "/lights/0/file: expected a regular file, got a character device"},
    };
    for (const auto& [what, text, needle] : cases) {
        SCOPED_TRACE(what);
        write_text(dir + "/scene.json", text);
        expect_input_error(render_scene(dir + "/scene.json"), needle);
    }
    // The scene itself.
    expect_input_error(render_scene(dir + "/folder.json"), "folder.json: expected a regular scene file, got a directory");
    expect_input_error(render_scene(dir + "/fifo.json"), "fifo.json: expected a regular scene file, got a FIFO");
}

// A missing texture: one error before rendering (was: every frame failed, exit 1).
TEST(HostileInputs, AMissingTextureIsAnInputErrorBeforeRendering) {
    const std::string dir = scratch("missing_texture");
    std::string s = scene_text();
    const std::string grey = "\"ground\": {\"type\": \"diffuse\", \"color\": 0.5}";
    s.replace(s.find(grey), grey.size(), R"("ground": {"type": "diffuse", "color": {"image": "nowhere.png"}})");
    s.replace(s.find(R"("spp": 1)"), 8, R"("spp": 1, "frames": [1, 3])");
    write_text(dir + "/scene.json", s);
    const Result r = render_scene(dir + "/scene.json");
    expect_input_error(r, "scene.json: /materials/ground/color/image: no such image: ");
    EXPECT_FALSE(contains(r.err, "frame 1 failed")) << r.err;
}

// Declared counts larger than the file: refused before allocating, naming the file.
TEST(HostileInputs, PlyDeclaredCountBombsAreRefusedBeforeAllocating) {
    const std::string dir = scratch("ply_bombs");
    const std::string props = "property float x\nproperty float y\nproperty float z\n";
    const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
    int n = 0;
    for (const std::string count : {"400000000", "4000000000", "18446744073709551615"})
        for (bool binary : {false, true}) {
            const std::string f = dir + "/bomb" + std::to_string(n++) + ".ply";
            write_text(f, ply("element vertex " + count + "\n" + props + face, binary ? std::string(12, '\0') : "0 0 0\n3 0 0 0\n", binary));
            SCOPED_TRACE(f + " declares " + count + " vertices");
            write_text(dir + "/scene.json", scene_text("", mesh_object(f)));
            const Result r = render_scene(dir + "/scene.json");
            report(std::string("refused PLY declaring ") + count + " vertices (" + (binary ? "binary" : "ascii") + ")", r);
            expect_input_error(r, f + ": the header declares " + count + " vertex elements, more than the");
            EXPECT_LT(r.rss_mb, SNOWFX_SANITIZED ? 1200 : 400);
        }
    // And faces.
    const std::string f = dir + "/face_bomb.ply";
    write_text(f, ply("element vertex 3\n" + props + "element face 4000000000\nproperty list uchar int vertex_indices\n",
                      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    write_text(dir + "/scene.json", scene_text("", mesh_object(f)));
    expect_input_error(render_scene(dir + "/scene.json"), "the header declares 4000000000 face elements");
}

// ASCII bodies that disagree with their header are errors on the right line.
TEST(HostileInputs, AsciiPlyBodiesMustMatchTheirHeader) {
    const std::string dir = scratch("ply_strict");
    const std::string head = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string faces = "element face 1\nproperty list uchar int vertex_indices\n";
    // Header: lines 1-9 (ply, format, 6 declarations, end_header); the body starts on line 10.
    struct Case { std::string what, body, needle; };
    const std::vector<Case> cases = {
        {"more faces than declared", "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n",
         "line 14: unexpected data \"3\" after the last element the header declares (does it declare too few face elements?)"},
        {"trailing garbage", "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\nhello\n", "line 14: unexpected data \"hello\""},
        {"an extra vertex value", "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n",
         "line 11: vertex 1: unexpected value \"7\" after the 3 properties the header declares"},
        {"an extra face index", "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 2\n", "line 13: face 0: unexpected value \"2\""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        const std::string f = dir + "/m.ply";
        write_text(f, ply(head + faces, c.body));
        write_text(dir + "/scene.json", scene_text("", mesh_object(f)));
        expect_input_error(render_scene(dir + "/scene.json"), f + ": " + c.needle);
    }
    // Control: the well-formed file renders.
    write_text(dir + "/m.ply", ply(head + faces, "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    EXPECT_EQ(render_scene(dir + "/scene.json").code, 0);
}

// Numbers no double holds: in the scene, in a -D value (was: exit 5, nlohmann's raw "number overflow").
TEST(HostileInputs, NumbersBeyondDoubleAreInputErrorsNamingTheirPath) {
    const std::string dir = scratch("overflow");
    std::string s = scene_text();
    s.replace(s.find(R"("spp": 1)"), 8, R"("spp": 1, "exposure": 1e400)");
    write_text(dir + "/scene.json", s);
    expect_input_error(render_scene(dir + "/scene.json"),
                       "scene.json: /render/exposure: the number 1e400 is out of range");
    const std::string ok = write_scene(scratch("overflow_d"));
    expect_input_error(snowfx({"render", ok, "-D", "render/exposure=1e400"}),
                       "-D render/exposure=1e400: the number 1e400 is out of range");
    expect_input_error(snowfx({"render", ok, "-D", "camera/position=[0,1e999,3]"}), "the number 1e999 is out of range");
}
