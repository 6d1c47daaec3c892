// The shared memory limit (snowfx/common/memory_limit.h), used by the plugin's
// require_memory and the renderer's check_memory.
#include "snowfx/common/memory_limit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace snowfx::common;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
    const std::filesystem::path p = std::filesystem::path(SNOWFX_TEST_TMP) / name;
    std::ofstream(p) << text;
    return p.string();
}

}  // namespace

TEST(MemoryLimit, CgroupFileIsABytesCountOrNoLimit) {
    EXPECT_EQ(read_cgroup_limit(write_file("cg_v2", "4294967296\n").c_str()), uint64_t(4294967296));
    // cgroup v2 writes "max" when there is no limit; a missing file is no cgroup.
    EXPECT_EQ(read_cgroup_limit(write_file("cg_max", "max\n").c_str()), 0u);
    EXPECT_EQ(read_cgroup_limit(write_file("cg_zero", "0\n").c_str()), 0u);
    EXPECT_EQ(read_cgroup_limit(write_file("cg_empty", "").c_str()), 0u);
    EXPECT_EQ(read_cgroup_limit((std::string(SNOWFX_TEST_TMP) + "/no_such_cgroup_file").c_str()), 0u);
}

TEST(MemoryLimit, DefaultIsFourFifthsOfTheSmallerOfMachineAndCgroup) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    ASSERT_GT(pages, 0) << "sysconf(_SC_PHYS_PAGES) failed: this test needs the machine's memory size";
    ASSERT_GT(page, 0);
    uint64_t available = uint64_t(pages) * uint64_t(page);
    if (const uint64_t cg = cgroup_memory_limit()) available = std::min(available, cg);
    const uint64_t limit = default_memory_limit();
    EXPECT_GT(limit, 0u);
    // 80 %: machine / 5 * 4 rounds down by less than 4 bytes.
    EXPECT_LE(limit, available);
    EXPECT_NEAR(double(limit), 0.8 * double(available), 5.0);
}

TEST(MemoryLimit, SizesPrintInDecimalGigabytes) {
    EXPECT_EQ(format_gb(19.9e9), "19.9 GB");
    EXPECT_EQ(format_gb(335e9), "335.0 GB");
    EXPECT_EQ(format_gb(1e8), "0.1 GB");          // from 0.1 GB up: one decimal
    EXPECT_EQ(format_gb(5e7), "0.050 GB");        // below: three, so small sizes are not "0.0 GB"
    EXPECT_EQ(format_gb(0), "0.000 GB");
}
