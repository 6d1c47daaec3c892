// Running a Slurm client (sbatch, scontrol) without a shell: argv as given,
// stdout captured, stderr passed through.
#pragma once

#include <string>
#include <vector>

namespace snowfx::farm {

struct ProcessResult {
    int exit_code = -1;       // -1: could not start (e.g. not installed)
    std::string out;          // its stdout
    std::string err;          // its stderr
};

ProcessResult run_process(const std::vector<std::string>& argv);

}  // namespace snowfx::farm
