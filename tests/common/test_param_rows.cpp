// The shared parameter-row builders over both kinds of row the project has:
// one that lists enum values as "a|b|c" and cannot be required (the
// plugin's ParamDef), one that lists them one by one and can (the renderer's
// ParamSpec). Each builder fills exactly its fields and leaves the others
// at the row's own defaults.
#include "snowfx/common/param_rows.h"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::common {
namespace {

enum class Kind { Bool, Int, Float, Vec3, Color, Enum, String, Path };

// The fields both sides' rows have; EnumList: how the enum values are held.
template <class EnumList>
struct RowFields {
    std::string name;
    Kind type = Kind::Float;
    double default_number[3] = {0, 0, 0};
    std::string default_string;
    double min_value = -1e300, max_value = 1e300;
    EnumList enum_values;
    std::string unit;
    std::string doc;
};
struct JoinedRow : RowFields<std::string> {};  // like ParamDef
struct ListedRow : RowFields<std::vector<std::string>> {  // like ParamSpec
    bool required = false;
};

struct KindNames {
    using Type = Kind;
    static constexpr Kind Bool = Kind::Bool, Float = Kind::Float, Vec3 = Kind::Vec3, Enum = Kind::Enum;
};

}  // namespace

template <>
struct ParamRowTypes<JoinedRow> : KindNames {};
template <>
struct ParamRowTypes<ListedRow> : KindNames {};

namespace {

template <class Row>
class ParamRowsTest : public ::testing::Test {};
using RowTypes = ::testing::Types<JoinedRow, ListedRow>;
TYPED_TEST_SUITE(ParamRowsTest, RowTypes);

template <class Row>
void expect_numbers(const Row& r, std::array<double, 3> def, double lo, double hi) {
    for (int i = 0; i < 3; ++i) EXPECT_EQ(r.default_number[i], def[size_t(i)]) << r.name << " [" << i << "]";
    EXPECT_EQ(r.min_value, lo) << r.name;
    EXPECT_EQ(r.max_value, hi) << r.name;
}

TYPED_TEST(ParamRowsTest, NumberFillsItsFieldsOnly) {
    using R = ParamRows<TypeParam>;
    for (Kind k : {Kind::Bool, Kind::Int, Kind::Float}) {
        const TypeParam r = R::number("n", k, -2.5, -1e6, 7, "m", "a doc");
        EXPECT_EQ(r.name, "n");
        EXPECT_EQ(r.type, k);
        expect_numbers(r, {-2.5, 0, 0}, -1e6, 7);
        EXPECT_EQ(r.unit, "m");
        EXPECT_EQ(r.doc, "a doc");
        EXPECT_EQ(r.default_string, "");
        EXPECT_TRUE(r.enum_values.empty());
    }
    const TypeParam f = R::real("f", 0.25, 0, 1, "1/m", "d");
    EXPECT_EQ(f.type, Kind::Float);
    expect_numbers(f, {0.25, 0, 0}, 0, 1);
    EXPECT_EQ(f.unit, "1/m");
}

TYPED_TEST(ParamRowsTest, FlagHasNoRange) {
    using R = ParamRows<TypeParam>;
    for (bool def : {false, true}) {
        const TypeParam r = R::flag("b", def, "d");
        EXPECT_EQ(r.type, Kind::Bool);
        expect_numbers(r, {def ? 1.0 : 0.0, 0, 0}, -1e300, 1e300);
        EXPECT_EQ(r.unit, "");
        EXPECT_EQ(r.doc, "d");
    }
}

TYPED_TEST(ParamRowsTest, Vec3DefaultsFromEveryForm) {
    using R = ParamRows<TypeParam>;
    struct Indexable {  // stands for glm::dvec3
        double c[3];
        double operator[](int i) const { return c[i]; }
    };
    expect_numbers(R::vec3("a", {1, -2, 3e9}, "m", "d"), {1, -2, 3e9}, -1e300, 1e300);
    expect_numbers(R::vec3("b", 0.5, "", "d"), {0.5, 0.5, 0.5}, -1e300, 1e300);
    expect_numbers(R::vec3("c", Indexable{{4, 5, -6}}, "", "d"), {4, 5, -6}, -1e300, 1e300);
    EXPECT_EQ(R::vec3("a", 0.0, "m", "d").type, Kind::Vec3);
    const TypeParam c = R::bounded_vec3("c", Kind::Color, {0.1, 0.2, 0.3}, 1e-3, 1, "", "tint");
    EXPECT_EQ(c.type, Kind::Color);
    expect_numbers(c, {0.1, 0.2, 0.3}, 1e-3, 1);
    EXPECT_EQ(c.doc, "tint");
}

TYPED_TEST(ParamRowsTest, ChoiceKeepsEveryValueInOrder) {
    using R = ParamRows<TypeParam>;
    const std::vector<std::vector<std::string>> lists = {{"only"}, {"a", "b"}, {"fresh", "fine", "", "ice"}};
    for (const auto& list : lists) {
        std::string joined;
        for (const auto& v : list) joined += (&v == &list[0] ? "" : "|") + v;
        const TypeParam r = R::choice("e", list.back(), joined, "d");
        EXPECT_EQ(r.type, Kind::Enum);
        EXPECT_EQ(r.default_string, list.back());
        if constexpr (std::is_same_v<decltype(r.enum_values), std::string>) EXPECT_EQ(r.enum_values, joined);
        else EXPECT_EQ(r.enum_values, list);
        expect_numbers(r, {0, 0, 0}, -1e300, 1e300);
    }
}

TYPED_TEST(ParamRowsTest, TextKeepsTypeAndDefault) {
    using R = ParamRows<TypeParam>;
    const TypeParam r = R::text("file", Kind::Path, "a b.exr", "d");
    EXPECT_EQ(r.type, Kind::Path);
    EXPECT_EQ(r.default_string, "a b.exr");
    EXPECT_EQ(r.doc, "d");
    expect_numbers(r, {0, 0, 0}, -1e300, 1e300);
}

TEST(ParamRows, RequiredOnlyWhereTheRowCanSayIt) {
    EXPECT_TRUE(ParamRows<ListedRow>::text("file", Kind::Path, "", "d", true).required);
    EXPECT_FALSE(ParamRows<ListedRow>::text("file", Kind::Path, "", "d").required);
    EXPECT_NO_THROW(ParamRows<JoinedRow>::text("s", Kind::String, "x", "d"));
    EXPECT_THROW(ParamRows<JoinedRow>::text("s", Kind::String, "", "d", true), std::logic_error);
}

TEST(ParamRows, SplitChoices) {
    EXPECT_EQ(split_choices("a|b|c"), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_EQ(split_choices("one"), (std::vector<std::string>{"one"}));
    EXPECT_EQ(split_choices("a||"), (std::vector<std::string>{"a", "", ""}));
}

}  // namespace
}  // namespace snowfx::common
