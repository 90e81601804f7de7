#include "test_util.hpp"

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace eou::test {

std::string source_path(const std::string& relative) {
    return std::string(EOU_SOURCE_DIR) + "/" + relative;
}

int CsvTable::column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == name) return static_cast<int>(i);
    return -1;
}

static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : line) {
        if (c == ',') {
            out.push_back(cur);
            cur.clear();
        } else if (c != '\r') {
            cur += c;
        }
    }
    out.push_back(cur);
    return out;
}

CsvTable read_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    CsvTable t;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (t.columns.empty()) t.columns = split(line);
        else t.rows.push_back(split(line));
    }
    return t;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string write_straight_survey(const std::string& path, std::size_t n, std::size_t md_step,
                                  const std::string& inc_azi, const std::string& header) {
    std::string text = header + "md,inc,azi\n";
    text.reserve(text.size() + n * (12 + inc_azi.size()));
    for (std::size_t k = 0; k < n; ++k) {
        text += std::to_string(k * md_step);
        text += ',';
        text += k == 0 ? std::string("0,0") : inc_azi;
        text += '\n';
    }
    write_file(path, text);
    return path;
}

std::string temp_dir() {
    static std::atomic<int> counter{0};
    auto base = std::filesystem::temp_directory_path() /
                ("eou-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(base);
    std::filesystem::create_directories(base);
    return base.string();
}

const std::string& scratch_dir() {
    static const std::string dir = temp_dir() + "/";
    return dir;
}

static std::string quote(const std::string& s) {
    std::string o = "'";
    for (char c : s) {
        if (c == '\'') o += "'\\''";
        else o += c;
    }
    return o + "'";
}

CliResult run_cli(const std::vector<std::string>& args, const std::string& stdin_text) {
    const std::string dir = temp_dir();
    const std::string in_path = dir + "/stdin", out_path = dir + "/stdout", err_path = dir + "/stderr";
    write_file(in_path, stdin_text);
    std::string cmd = "cd " + quote(EOU_SOURCE_DIR) + " && " + quote(EOU_BINARY);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " <" + quote(in_path) + " >" + quote(out_path) + " 2>" + quote(err_path);
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_file(out_path);
    r.err = read_file(err_path);
    std::filesystem::remove_all(dir);
    return r;
}

} // namespace eou::test
