// Running the snowfx executable from a CLI test: exit code, stdout, stderr.
// (tests/reliability/harness.h is the heavier runner with timeouts, signals
// and memory; these tests need none of that.)
#pragma once

#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace cli_test {

struct Result {
    int code = -1;
    std::string out, err;
};

inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

inline std::string tmp(const std::string& name) { return std::string(SNOWFX_TEST_TMP) + "/" + name; }

// Runs `ENV BIN ARGS` through the shell. The logs are named by process and
// call: ctest runs these tests as parallel processes in one scratch folder,
// and a counter alone let them share (and truncate) each other's logs.
inline Result run_snowfx(const std::string& args, const std::string& env = "", const std::string& bin = SNOWFX_BIN) {
    static int n = 0;
    const std::string id = std::to_string(getpid()) + "_" + std::to_string(++n);
    const std::string o = tmp("stdout" + id), e = tmp("stderr" + id);
    const int status = std::system((env + " " + bin + " " + args + " >" + o + " 2>" + e).c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(o);
    r.err = slurp(e);
    return r;
}

}  // namespace cli_test
