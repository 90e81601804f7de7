// Every YAML format eou reads (IPM, datasheet, EKF scenario) refuses a duplicate key and a
// second document with their line:col, instead of keeping one of the values silently.
#include "test_util.hpp"

#include "eou/error.hpp"
#include "eou/io/datasheet_yaml.hpp"
#include "eou/io/ekf_scenario.hpp"
#include "eou/io/ipm_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>

namespace {

std::string error_of(const std::function<void()>& load) {
    try {
        load();
    } catch (const eou::InputError& e) {
        return e.what();
    }
    return "";
}

void expect_refused(const std::function<void(const std::string&)>& load, const std::string& good,
                    const std::string& name) {
    SCOPED_TRACE(name);
    ASSERT_EQ(error_of([&] { load(good); }), "");
    // Duplicate top-level key: the copy is appended as the last line.
    const std::size_t lines = static_cast<std::size_t>(std::count(good.begin(), good.end(), '\n'));
    std::string first_key; // the first top-level key (first line not a comment, blank or indented)
    std::size_t first_key_line = 0;
    for (std::size_t pos = 0; pos < good.size() && first_key.empty();) {
        const std::size_t end = good.find('\n', pos);
        const std::string line = good.substr(pos, end - pos);
        ++first_key_line;
        if (!line.empty() && line[0] != '#' && line[0] != ' ') first_key = line.substr(0, line.find(':'));
        pos = end == std::string::npos ? good.size() : end + 1;
    }
    ASSERT_FALSE(first_key.empty());
    ASSERT_EQ(good.back(), '\n');
    const std::string dup = good + first_key + ": 2\n";
    const std::string e1 = error_of([&] { load(dup); });
    EXPECT_NE(e1.find(name + ":" + std::to_string(lines + 1) + ":1: duplicate key '" + first_key + "'"),
              std::string::npos)
        << e1;
    // A second document: named at its first key (after the '---' line and its comments).
    const std::string e2 = error_of([&] { load(good + "---\n" + good); });
    EXPECT_NE(e2.find(name + ":" + std::to_string(lines + 1 + first_key_line) +
                      ":1: a second YAML document"),
              std::string::npos)
        << e2;
    // A trailing document marker with nothing after it is not a second document.
    EXPECT_EQ(error_of([&] { load(good + "---\n"); }), "");
}

} // namespace

TEST(YamlDocument, IpmDatasheetAndScenarioRefuseDuplicateKeysAndSecondDocuments) {
    expect_refused([](const std::string& t) { eou::io::load_ipm_yaml_string(t, "m.yaml"); },
                   eou::test::read_file(eou::test::source_path("models/iscwsa-mwd-rev4.yaml")),
                   "m.yaml");
    expect_refused([](const std::string& t) { eou::io::load_datasheet_yaml_string(t, "d.yaml"); },
                   eou::test::read_file(eou::test::source_path("models/datasheets/stim300.yaml")),
                   "d.yaml");
    expect_refused([](const std::string& t) { eou::io::read_ekf_scenario_string(t, "s.yaml"); },
                   eou::test::read_file(eou::test::source_path("tests/data/ekf/good_minimal.yaml")),
                   "s.yaml");
}

TEST(YamlDocument, NestedDuplicateNamesItsLine) {
    const std::string ds = "datasheet_format: 1\nsensor: {name: X}\ngyro:\n"
                           "  bias_instability: {value: 0.5, unit: deg/hr}\n"
                           "  bias_instability: {value: 5, unit: deg/hr}\n";
    const std::string e = error_of([&] { eou::io::load_datasheet_yaml_string(ds, "x.yaml"); });
    EXPECT_NE(e.find("x.yaml:5:3: duplicate key 'bias_instability'"), std::string::npos) << e;
}

// yaml-cpp 0.7 does not consume a ',' outside a flow collection: YAML::LoadAll then loops for
// ever on empty documents (found by fuzz_program_yaml) and YAML::Load returns null as if the
// file were empty. Every reader refuses it at the ',' instead, and stays bounded.
TEST(YamlDocument, StrayCommaIsRefusedAtItsColumnNotLooped) {
    const std::string ds = "datasheet_format: 1\nsensor: {name: X}\n";
    for (const std::string& text : {std::string(","), std::string(" , MWD, run 2\n"),
                                    std::string("# comment\n  ,\n")}) {
        SCOPED_TRACE(text);
        const std::string e = error_of([&] { eou::io::load_datasheet_yaml_string(text, "c.yaml"); });
        const std::size_t col = text.find(',') - (text.rfind('\n', text.find(',')) == std::string::npos
                                                      ? 0
                                                      : text.rfind('\n', text.find(',')) + 1);
        const std::string line = text[0] == '#' ? "2" : "1";
        EXPECT_NE(e.find("c.yaml:" + line + ":" + std::to_string(col + 1) + ": unexpected ','"),
                  std::string::npos)
            << e;
    }
    // After a good first document the parser reports the stray ',' itself.
    EXPECT_NE(error_of([&] { eou::io::load_datasheet_yaml_string(ds + ",\n", "c.yaml"); }), "");
    EXPECT_NE(error_of([&] { eou::io::load_ipm_yaml_string(", a\n", "m.yaml"); }).find("m.yaml:1:1:"),
              std::string::npos);
}
