#include "scene/mesh_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

using namespace snowfx;

namespace {

// A small mesh with every kind of vertex data: a quad and a triangle.
TriangleMesh sample_mesh() {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5f}, {0, 1, -0.25f}, {2, 0.5f, 1e-3f}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0.6f, 0.8f}, {0, 1, 0}, {1, 0, 0}};
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5f, 0.25f}};
    m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 2};
    m.attributes.push_back({"snow_depth", 1, {0.1f, 0.2f, 0.0f, 0.05f, 1.5f}});
    m.attributes.push_back({"color", 3, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5f, 0.5f, 0.5f, 1, 1, 1}});
    return m;
}

void expect_same(const TriangleMesh& a, const TriangleMesh& b) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (size_t i = 0; i < a.positions.size(); ++i) EXPECT_EQ(a.positions[i], b.positions[i]) << i;
    ASSERT_EQ(a.normals.size(), b.normals.size());
    for (size_t i = 0; i < a.normals.size(); ++i) EXPECT_EQ(a.normals[i], b.normals[i]) << i;
    ASSERT_EQ(a.uvs.size(), b.uvs.size());
    for (size_t i = 0; i < a.uvs.size(); ++i) EXPECT_EQ(a.uvs[i], b.uvs[i]) << i;
    EXPECT_EQ(a.indices, b.indices);
}

void expect_same_attributes(const TriangleMesh& a, const TriangleMesh& b) {
    for (auto& at : a.attributes) {
        const VertexAttribute* bt = b.attribute(at.name);
        ASSERT_NE(bt, nullptr) << at.name;
        EXPECT_EQ(bt->components, at.components);
        EXPECT_EQ(bt->data, at.data) << at.name;
    }
}

// PLY writers for the formats our exporter does not produce.
std::string ply_header(const char* format, size_t nv, size_t nf) {
    return std::string("ply\nformat ") + format + " 1.0\ncomment test\nelement vertex " + std::to_string(nv) +
           "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
           "property float u\nproperty float v\nproperty float snow_depth\nproperty float red\nproperty float green\n"
           "property float blue\nelement face " + std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string ply_ascii(const TriangleMesh& m) {
    std::string s = ply_header("ascii", m.positions.size(), m.triangle_count());
    char buf[64];
    for (size_t i = 0; i < m.positions.size(); ++i) {
        float v[12] = {m.positions[i].x, m.positions[i].y, m.positions[i].z, m.normals[i].x, m.normals[i].y, m.normals[i].z,
                       m.uvs[i].x, m.uvs[i].y, m.attributes[0].data[i], m.attributes[1].data[3 * i],
                       m.attributes[1].data[3 * i + 1], m.attributes[1].data[3 * i + 2]};
        for (float x : v) {
            std::snprintf(buf, sizeof buf, "%.9g ", x);
            s += buf;
        }
        s += "\n";
    }
    for (size_t t = 0; t < m.triangle_count(); ++t)
        s += "3 " + std::to_string(m.indices[3 * t]) + " " + std::to_string(m.indices[3 * t + 1]) + " " +
             std::to_string(m.indices[3 * t + 2]) + "\n";
    return s;
}

template <typename T>
void put_be(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (size_t i = 0; i < sizeof(T); ++i) s += b[sizeof(T) - 1 - i];  // this test host is little-endian
}

std::string ply_binary_be(const TriangleMesh& m) {
    std::string s = ply_header("binary_big_endian", m.positions.size(), m.triangle_count());
    for (size_t i = 0; i < m.positions.size(); ++i) {
        float v[12] = {m.positions[i].x, m.positions[i].y, m.positions[i].z, m.normals[i].x, m.normals[i].y, m.normals[i].z,
                       m.uvs[i].x, m.uvs[i].y, m.attributes[0].data[i], m.attributes[1].data[3 * i],
                       m.attributes[1].data[3 * i + 1], m.attributes[1].data[3 * i + 2]};
        for (float x : v) put_be(s, x);
    }
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        s += char(3);
        for (int k = 0; k < 3; ++k) put_be(s, int32_t(m.indices[3 * t + size_t(k)]));
    }
    return s;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

const char* kAsciiHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

}  // namespace

TEST(MeshIO, PlyBinaryLittleEndianRoundTrip) {
    TriangleMesh m = sample_mesh();
    TriangleMesh back = parse_ply(format_ply_binary(m), "le.ply");
    expect_same(m, back);
    expect_same_attributes(m, back);
}

TEST(MeshIO, PlyAsciiRoundTrip) {
    TriangleMesh m = sample_mesh();
    TriangleMesh back = parse_ply(ply_ascii(m), "ascii.ply");
    expect_same(m, back);  // %.9g prints floats exactly
    expect_same_attributes(m, back);
}

TEST(MeshIO, PlyBinaryBigEndianRoundTrip) {
    TriangleMesh m = sample_mesh();
    TriangleMesh back = parse_ply(ply_binary_be(m), "be.ply");
    expect_same(m, back);
    expect_same_attributes(m, back);
}

TEST(MeshIO, ObjRoundTripThroughFiles) {
    TriangleMesh m = sample_mesh();
    std::string path = std::string(SNOWFX_TEST_TMP) + "/round.obj";
    write_mesh(m, path);
    TriangleMesh back = read_mesh(path);
    expect_same(m, back);
    std::string ply = std::string(SNOWFX_TEST_TMP) + "/round.ply";
    write_mesh(m, ply);
    TriangleMesh back_ply = read_mesh(ply);
    expect_same(m, back_ply);
    expect_same_attributes(m, back_ply);
    // No temporary file left beside the outputs.
    for (auto& e : std::filesystem::directory_iterator(SNOWFX_TEST_TMP))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(MeshIO, PlyPolygonsUcharColoursAndExtraProperties) {
    std::string text =
        "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\n"
        "element face 2\nproperty list uchar uint vertex_indices\nproperty int flags\nelement edge 1\n"
        "property int vertex1\nproperty int vertex2\nend_header\n"
        "0 0 0 255 0 0 0.5\n1 0 0 0 255 0 0.25\n1 1 0 0 0 255 1\n0 1 0 51 51 51 0\n2 2 2 0 0 0 0.75\n"
        "4 0 1 2 3 7\n3 1 4 2 0\n0 1\n";
    TriangleMesh m = parse_ply(text, "poly.ply");
    EXPECT_EQ(m.triangle_count(), 3u);  // a quad as a fan of 2, plus a triangle
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
    const VertexAttribute* c = m.attribute("color");
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->components, 3u);
    EXPECT_FLOAT_EQ(c->data[0], 1.0f);
    EXPECT_FLOAT_EQ(c->data[9], 0.2f);  // 51 / 255
    const VertexAttribute* conf = m.attribute("confidence");
    ASSERT_NE(conf, nullptr);
    EXPECT_EQ(conf->data, (std::vector<float>{0.5f, 0.25f, 1, 0, 0.75f}));
    EXPECT_TRUE(m.normals.empty());
}

TEST(MeshIO, ObjIndexFormsNegativeIndicesAndPolygons) {
    std::string text =
        "# test\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
        "usemtl x\ns off\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4//-1 -3//-1 -2//-1\nf 1 2 4\nf 2/2 3/3 4/4\n";
    TriangleMesh m = parse_obj(text, "forms.obj");
    EXPECT_EQ(m.triangle_count(), 5u);
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    ASSERT_EQ(m.normals.size(), m.positions.size());
    // Face 2 uses negative indices: -4 is vertex 1 (the first).
    EXPECT_EQ(m.positions[m.indices[6]], glm::vec3(0, 0, 0));
    EXPECT_EQ(m.positions[m.indices[7]], glm::vec3(1, 0, 0));
    EXPECT_EQ(m.positions[m.indices[8]], glm::vec3(1, 1, 0));
    // Corners with the same v/vt/vn share one vertex; the quad's 4 corners make 4 vertices.
    EXPECT_EQ(m.indices[0], m.indices[3]);
}

TEST(MeshIO, MalformedPlyHeaders) {
    EXPECT_EQ(error_of([] { parse_ply("PLY\n", "a.ply"); }), "a.ply: not a PLY file (the first line is not \"ply\")");
    EXPECT_EQ(error_of([] { parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n", "a.ply"); }),
              "a.ply: line 2: unknown PLY format \"binary_middle_endian\"");
    EXPECT_EQ(error_of([] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "a.ply"); }),
              "a.ply: truncated PLY header (no end_header)");
    EXPECT_EQ(error_of([] { parse_ply("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n", "a.ply"); }),
              "a.ply: line 3: unknown header keyword \"elemnt\"");
    EXPECT_EQ(error_of([] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n", "a.ply"); }),
              "a.ply: line 4: unknown property type \"half\"");
}

TEST(MeshIO, PlyNanCoordinateIsRejectedWithItsLine) {
    std::string t = std::string(kAsciiHead) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
    EXPECT_EQ(error_of([&] { parse_ply(t, "n.ply"); }),
              "n.ply: line 11: vertex 1: coordinate is not a finite number (NaN or infinite)");
}

TEST(MeshIO, PlyIndexOutOfRange) {
    std::string t = std::string(kAsciiHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n";
    EXPECT_EQ(error_of([&] { parse_ply(t, "i.ply"); }),
              "i.ply: line 13: face 0: vertex index 3 out of range (the file has 3 vertices)");
    std::string neg = std::string(kAsciiHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n";
    EXPECT_EQ(error_of([&] { parse_ply(neg, "i.ply"); }),
              "i.ply: line 13: face 0: vertex index -1 out of range (the file has 3 vertices)");
}

TEST(MeshIO, PlyTruncatedAsciiAndBinary) {
    std::string t = std::string(kAsciiHead) + "0 0 0\n1 0 0\n";  // too short for the counts: refused before reading
    EXPECT_EQ(error_of([&] { parse_ply(t, "t.ply"); }),
              "t.ply: the header declares 3 vertex elements, more than the 12 bytes after it can hold (a wrong count, "
              "or a truncated file)");
    std::string t2 = std::string(kAsciiHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n";  // long enough, cut in the last face
    EXPECT_EQ(error_of([&] { parse_ply(t2, "t.ply"); }),
              "t.ply: line 14: face 0: unexpected end of file (the header declares more data: truncated file?)");
    std::string bin = format_ply_binary(sample_mesh());
    bin.resize(bin.size() - 5);
    EXPECT_EQ(error_of([&] { parse_ply(bin, "t.ply"); }),
              "t.ply: face 2: unexpected end of file (the header declares more data: truncated file?)");
}

TEST(MeshIO, PlyDegenerateFaceAndGarbageToken) {
    std::string t = std::string(kAsciiHead) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n";
    EXPECT_EQ(error_of([&] { parse_ply(t, "d.ply"); }), "d.ply: line 13: face 0: a face needs at least 3 vertices, got 2");
    std::string g = std::string(kAsciiHead) + "0 0 0\n1 0x 0\n0 1 0\n3 0 1 2\n";
    EXPECT_EQ(error_of([&] { parse_ply(g, "g.ply"); }), "g.ply: line 11: vertex 1: expected a number, got \"0x\"");
}

TEST(MeshIO, MalformedObj) {
    EXPECT_EQ(error_of([] { parse_obj("v 0 0 0\nv 1 0 0\nv 0 nan 0\n", "a.obj"); }),
              "a.obj: line 3: vertex coordinate is not a finite number (NaN or infinite)");
    EXPECT_EQ(error_of([] { parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "a.obj"); }),
              "a.obj: line 4: vertex index 4 out of range (3 defined so far)");
    EXPECT_EQ(error_of([] { parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 2 3\n", "a.obj"); }),
              "a.obj: line 4: vertex index -4 out of range (3 defined so far)");
    EXPECT_EQ(error_of([] { parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", "a.obj"); }),
              "a.obj: line 4: texture coordinate index 1 out of range (0 defined so far)");
    EXPECT_EQ(error_of([] { parse_obj("v 0 0\n", "a.obj"); }), "a.obj: line 1: expected a number, got the end of the line");
    EXPECT_EQ(error_of([] { parse_obj("v 0 0 0\nv 1 0 0\nf 1 2\n", "a.obj"); }),
              "a.obj: line 3: a face needs at least 3 vertices, got 2");
}

TEST(MeshIO, MissingFileAndUnknownExtension) {
    EXPECT_EQ(error_of([] { read_mesh("/nonexistent/x.ply"); }), "/nonexistent/x.ply: no such mesh file");
    EXPECT_EQ(error_of([] { read_mesh("/nonexistent/x.stl"); }), "/nonexistent/x.stl: unknown mesh format (expected .ply or .obj)");
}
