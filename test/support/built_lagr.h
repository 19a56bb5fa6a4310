// The `lagr` binary built beside a test binary (build/lagr for build/test/*_test), for tests that
// need a fresh process of the real binary (exec'd, not a fork of the test) or its path for a script.
#pragma once

#include <string>
#include <vector>

namespace lagr::testing {

// Its path (build/lagr when /proc/self/exe cannot be read).
std::string built_lagr_path();
// Runs it with args, stdout and stderr into output_path; its exit status, -1 when a signal ended
// it, -1000 when it could not be waited for.
int exec_built_lagr(const std::vector<std::string>& args, const std::string& output_path);

}  // namespace lagr::testing
