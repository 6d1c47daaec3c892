#include "scene/param_reader.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace snowfx;

namespace {
ParamTable table() {
    ParamTable t = {ParamRow::number("flag", ParamType::Bool, 1, 0, 1, "", ""),
                    ParamRow::number("count", ParamType::Int, 3, 1, 10, "", ""),
                    ParamRow::number("size", ParamType::Float, 0.5, 0, 2, "m", ""),
                    ParamRow::bounded_vec3("dir", ParamType::Vec3, {0, 1, 0}, -1, 1, "", "")};
    ParamSpec e;
    e.name = "mode";
    e.type = ParamType::Enum;
    e.enum_values = {"fast", "slow"};
    e.default_string = "fast";
    t.push_back(e);
    ParamSpec f;
    f.name = "file";
    f.type = ParamType::Path;
    f.required = true;
    t.push_back(f);
    return t;
}

// The folder paths resolve against; a Path is an input file, so its files exist.
std::string base() {
    static const std::string dir = [] {
        const std::string d = std::string(SNOWFX_TEST_TMP) + "/params_base";
        std::filesystem::create_directories(d + "/a");
        std::ofstream(d + "/x") << "x";
        std::ofstream(d + "/a/b.vdb") << "x";
        return d;
    }();
    return dir;
}

std::string error_of(const std::string& text) {
    try {
        JsonSource src{"p.json"};
        json j = parse_json_strict(text, "p.json");
        ObjectReader r(src, j, "/params");
        read_params(r, table(), base());
        r.finish();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}
}  // namespace

TEST(Params, DefaultsAndExplicitValues) {
    JsonSource src{"p.json"};
    json j = json::parse(R"({"count": 7, "file": "a/b.vdb", "mode": "slow"})");
    ObjectReader r(src, j, "/params");
    ParamSet p = read_params(r, table(), base());
    r.finish();
    EXPECT_TRUE(p.get_bool("flag"));
    EXPECT_EQ(p.get_int("count"), 7);
    EXPECT_DOUBLE_EQ(p.get_float("size"), 0.5);
    EXPECT_DOUBLE_EQ(p.get_float("count"), 7.0);  // ints read as floats too
    EXPECT_EQ(p.get_vec3("dir"), glm::dvec3(0, 1, 0));
    EXPECT_EQ(p.get_string("mode"), "slow");
    EXPECT_EQ(p.get_string("file"), base() + "/a/b.vdb");
    EXPECT_EQ(p.explicit_names, (std::vector<std::string>{"count", "mode", "file"}));
    EXPECT_THROW(p.get_float("mode"), std::logic_error);
    EXPECT_THROW(p.get_int("nothing"), std::logic_error);
}

TEST(Params, EveryTypeIsChecked) {
    EXPECT_EQ(error_of(R"({"file": "x", "flag": 1})"), "p.json: /params/flag: expected true or false, got the number 1");
    EXPECT_EQ(error_of(R"({"file": "x", "count": 11})"), "p.json: /params/count: expected an integer in [1, 10], got 11");
    EXPECT_EQ(error_of(R"({"file": "x", "size": "big"})"), "p.json: /params/size: expected a number in [0, 2], got a string");
    EXPECT_EQ(error_of(R"({"file": "x", "dir": [0, 2, 0]})"), "p.json: /params/dir/1: expected a number in [-1, 1], got 2");
    EXPECT_EQ(error_of(R"({"file": "x", "mode": "medium"})"), "p.json: /params/mode: expected one of fast, slow, got \"medium\"");
    EXPECT_EQ(error_of(R"({})"), "p.json: /params/file: required value missing (expected path)");
    // A path is an input file: it exists and is a regular file when the scene loads.
    EXPECT_EQ(error_of(R"({"file": "nothing"})"), "p.json: /params/file: no such file: " + base() + "/nothing");
    EXPECT_EQ(error_of(R"({"file": "a"})"), "p.json: /params/file: expected a regular file, got a directory: " + base() + "/a");
    EXPECT_EQ(error_of(R"({"file": "x", "szie": 1})"),
              "p.json: /params/szie: unknown key (expected one of: count, dir, file, flag, mode, size)");
}

TEST(Params, TableTextForHelp) {
    ParamTable t = table();
    EXPECT_EQ(default_text(t[3]), "[0, 1, 0]");
    EXPECT_EQ(range_text(t[1]), "[1, 10]");
    EXPECT_EQ(range_text(t[4]), "fast|slow");
    EXPECT_EQ(default_text(t[5]), "(required)");
}
