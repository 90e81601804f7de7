// Helpers shared by the unit tests: paths, CSV tables, running the CLI binary.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace eou::test {

std::string source_path(const std::string& relative); // EOU_SOURCE_DIR + "/" + relative

struct CsvTable {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
    int column(const std::string& name) const; // -1 when absent
};
CsvTable read_csv(const std::string& path); // skips '#' lines

struct CliResult {
    int exit_code = -1;
    std::string out, err;
};
// Runs the eou binary with `args` (shell-quoted here) and optional stdin text.
CliResult run_cli(const std::vector<std::string>& args, const std::string& stdin_text = "");

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
// A long synthetic survey CSV at `path` (the memory-limit tests): `header` lines (each ending
// in '\n'), then "md,inc,azi", station k at MD k * md_step with "0,0" at k = 0 and
// `inc_azi` (e.g. "12.5,45") after it. Returns path.
std::string write_straight_survey(const std::string& path, std::size_t n, std::size_t md_step,
                                  const std::string& inc_azi, const std::string& header = "");
std::string temp_dir(); // a fresh directory per call
// One directory per test process, with a trailing '/'. ctest runs each test in its own
// process, in parallel, so fixed file names under ::testing::TempDir() collide.
const std::string& scratch_dir();

} // namespace eou::test
