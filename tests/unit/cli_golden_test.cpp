// Golden CLI cases of tests/cli/cases.yaml (style.md: the README example is itself a golden
// test). Each case runs the built binary from the repository root; "{tmp}" in args, in the
// expected substrings and in file_contains names a fresh directory of the case.
#include "test_util.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

using namespace eou::test;

namespace {

struct CliCase {
    std::string name;
    int line = 0;
    YAML::Node node;
};

void PrintTo(const CliCase& c, std::ostream* os) { *os << "tests/cli/cases.yaml:" << c.line; }

std::vector<CliCase> load() {
    YAML::Node root = YAML::LoadFile(source_path("tests/cli/cases.yaml"));
    std::vector<CliCase> out;
    for (const auto& c : root["cases"]) out.push_back({c["name"].as<std::string>(), c.Mark().line + 1, c});
    return out;
}

class CliGolden : public ::testing::TestWithParam<CliCase> {};

TEST_P(CliGolden, Case) {
    const CliCase& c = GetParam();
    // "{tmp}" in an argument or a file name is a fresh directory of this case (for commands
    // that write files, e.g. batch --out-dir {tmp}/out); file_contains checks those files.
    const std::string tmp = temp_dir();
    auto expand = [&tmp](std::string s) {
        for (std::size_t p; (p = s.find("{tmp}")) != std::string::npos;) s.replace(p, 5, tmp);
        return s;
    };
    std::vector<std::string> args;
    for (const auto& a : c.node["args"]) args.push_back(expand(a.as<std::string>()));
    const std::string in = c.node["stdin"] ? c.node["stdin"].as<std::string>() : "";
    const CliResult r = run_cli(args, in);
    const std::string where = "tests/cli/cases.yaml:" + std::to_string(c.line) + " (" + c.name + ")";
    EXPECT_EQ(r.exit_code, c.node["exit"].as<int>()) << where << "\nstderr: " << r.err;
    if (c.node["stderr_contains"]) {
        for (const auto& s : c.node["stderr_contains"]) {
            EXPECT_NE(r.err.find(expand(s.as<std::string>())), std::string::npos)
                << where << ": stderr lacks \"" << s.as<std::string>() << "\"\nstderr: " << r.err;
        }
    }
    if (c.node["stdout_contains"]) {
        for (const auto& s : c.node["stdout_contains"]) {
            EXPECT_NE(r.out.find(expand(s.as<std::string>())), std::string::npos)
                << where << ": stdout lacks \"" << s.as<std::string>() << "\"";
        }
    }
    if (c.node["stdout_empty"] && c.node["stdout_empty"].as<bool>()) {
        EXPECT_EQ(r.out, "") << where;
    }
    if (c.node["file_contains"])
        for (const auto& f : c.node["file_contains"]) {
            const std::string path = expand(f["file"].as<std::string>());
            const std::string text = std::filesystem::exists(path) ? read_file(path) : "";
            EXPECT_TRUE(std::filesystem::exists(path)) << where << ": no file " << path;
            for (const auto& x : f["contains"])
                EXPECT_NE(text.find(x.as<std::string>()), std::string::npos)
                    << where << ": " << path << " lacks \"" << x.as<std::string>() << "\"\n" << text;
        }
    if (c.node["golden_stdout"]) {
        const std::string path = source_path(c.node["golden_stdout"].as<std::string>());
        EXPECT_EQ(r.out, read_file(path)) << where << ": stdout differs from " << path
                                          << " (regenerate only after checking the change)";
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, CliGolden, ::testing::ValuesIn(load()),
                         [](const auto& info) {
                             std::string n = info.param.name;
                             for (char& ch : n)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return n;
                         });

// docs/cli.md: on any error no output file is left behind. The model below overflows the
// covariance part-way through the survey, after the output file has been opened.
TEST(CliAtomicOutput, NoPartialFileOnMidStreamFailure) {
    const std::string dir = temp_dir();
    write_file(dir + "/m.yaml",
               "ipm_format: 1\nmodel: {id: X, short_name: X, framework: Other}\nterms:\n"
               "  - {code: BIG, formula: {depth: \"1e200\"}, magnitude: 1, unit: m, propagation: S}\n");
    std::string survey = "md,inc,azi\n";
    for (int k = 0; k < 2000; ++k) survey += std::to_string(k) + ",1,0\n";
    write_file(dir + "/s.csv", survey);
    const std::string out = dir + "/out.csv";
    const CliResult r = run_cli({"run", "--model", dir + "/m.yaml", "--survey", dir + "/s.csv", "--output", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    for (const auto& e : std::filesystem::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find("out.csv"), std::string::npos) << e.path();
    // And a good run writes the file completely.
    const CliResult ok = run_cli({"run", "--model", "models/iscwsa-mwd-rev4.yaml", "--survey",
                                  "surveys/iscwsa-1.csv", "--output", out});
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_TRUE(std::filesystem::exists(out));
    std::filesystem::remove_all(dir);
}

} // namespace

// The README's exit-code table names every subcommand that `eou --help` lists (a command
// added later must say what its codes mean).
TEST(ReadmeExitCodes, EveryCommandIsListed) {
    const CliResult help = run_cli({"--help"});
    ASSERT_EQ(help.exit_code, 0);
    const std::string readme = read_file(source_path("README.md"));
    const auto table = readme.find("| command | 0 | 1 | 2 (besides bad input) |");
    ASSERT_NE(table, std::string::npos) << "README: per-command exit-code table";
    const std::string rows = readme.substr(table, readme.find("\n\n", table) - table);
    std::istringstream in(help.out);
    std::size_t commands = 0;
    bool in_list = false;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("Subcommands:", 0) == 0) {
            in_list = true;
            continue;
        }
        if (!in_list || line.size() < 3 || line[0] != ' ' || line[2] == ' ') continue;
        const std::string cmd = line.substr(2, line.find(' ', 2) - 2);
        ++commands;
        EXPECT_NE(rows.find("`eou " + cmd), std::string::npos) << "README exit table lacks " << cmd;
    }
    EXPECT_GE(commands, 12u) << help.out;
}
