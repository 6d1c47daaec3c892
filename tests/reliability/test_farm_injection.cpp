// farm submit writes values into an sbatch script (issue 27, "Security"):
// a newline in --job-name, --partition, --time or --log-dir used to start
// new script lines (a command ran; #SBATCH lines after it, --array
// included, were lost). Every value is validated; nothing is submitted.
#include "harness.h"

#include <sstream>

using namespace reliability;

namespace {

std::string farm_scene() {
    static const std::string s = [] {
        const std::string dir = scratch("farm_injection_scene");
        std::string text = scene_text();
        text.replace(text.find(R"("spp": 1)"), 8, R"("spp": 1, "frames": [1, 20])");
        write_text(dir + "/shot.json", text);
        return dir + "/shot.json";
    }();
    return s;
}

}  // namespace

TEST(FarmInjection, ValuesWithNewlinesOrQuotesAreRefused) {
    const std::string payload = "x\n#SBATCH --array=0-0\ntouch /tmp/snowfx_injected\n";
    for (const std::string option : {"--job-name", "--partition", "--time", "--log-dir"}) {
        for (const std::string& value : {payload, std::string("a\"b"), std::string("a\rb")}) {
            SCOPED_TRACE(option);
            const Result r = snowfx({"farm", "submit", farm_scene(), "--dry-run", option, value});
            EXPECT_EQ(r.code, 2) << r.describe();
            EXPECT_TRUE(contains(r.err, option + ": expected")) << r.err;
            EXPECT_EQ(r.out, "") << "a script was printed";
        }
    }
}

TEST(FarmInjection, ValidValuesGiveExactlyTheDirectivesAsked) {
    const std::string logs = std::string(SNOWFX_TEST_TMP) + "/farm logs";  // a space: quoted
    const Result r = snowfx({"farm", "submit", farm_scene(), "--dry-run", "--job-name", "shot_A-1.v2", "--partition",
                             "gpu,cpu", "--time", "1-12:00:00", "--log-dir", logs, "--chunk", "5"});
    ASSERT_EQ(r.code, 0) << r.describe();
    std::istringstream in(r.out);
    std::vector<std::string> directives;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("#SBATCH", 0) == 0) directives.push_back(line);
    const std::vector<std::string> want_prefixes = {"#SBATCH --job-name=shot_A-1.v2", "#SBATCH --array=1-20:5",
                                                    "#SBATCH --comment=", "#SBATCH --chdir=",
                                                    "#SBATCH --output=\"" + logs + "/shot_A-1.v2-%A_%a.log\"",
                                                    "#SBATCH --partition=gpu,cpu", "#SBATCH --time=1-12:00:00"};
    ASSERT_EQ(directives.size(), want_prefixes.size()) << r.out;
    for (size_t i = 0; i < directives.size(); ++i) EXPECT_EQ(directives[i].rfind(want_prefixes[i], 0), 0u) << directives[i];
}

// A scene file name with a newline gives a sanitised default job name.
TEST(FarmInjection, ADefaultJobNameFromAHostileFileNameIsSanitised) {
    const std::string dir = scratch("farm_hostile_name");
    const std::string scene = dir + "/shot\nrm -rf ~.json";
    fs::copy_file(farm_scene(), scene);
    const Result r = snowfx({"farm", "submit", scene, "--dry-run"});
    ASSERT_EQ(r.code, 0) << r.describe();
    EXPECT_TRUE(contains(r.out, "#SBATCH --job-name=snowfx-shot_rm_-rf__\n")) << r.out;
    EXPECT_FALSE(contains(r.out, "\nrm -rf")) << "a line of the script starts with the file name's second line:\n" << r.out;
    EXPECT_TRUE(contains(r.out, "shot\\x0arm -rf ~.json'")) << r.out;  // $'...' keeps it on the exec line
}
