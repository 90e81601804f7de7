// Inputs found by the libFuzzer targets (tests/fuzz, scripts/fuzz), kept as regression tests:
// each file under tests/data/fuzz/<target>/ is fed to that target's reader, which must either
// accept it or reject it with an eou::Error (message, exit 2), never crash or throw anything else.
#include "test_util.hpp"

#include "eou/datasheet.hpp"
#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/datasheet_yaml.hpp"
#include "eou/io/ekf_scenario.hpp"
#include "eou/io/inclinometer.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/iscwsa_json.hpp"
#include "eou/io/program_yaml.hpp"
#include "eou/io/sensor_log.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/tolerance.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::function<void(const std::string&)>>& readers() {
    static const std::map<std::string, std::function<void(const std::string&)>> r = {
        {"survey_csv", [](const std::string& t) { std::istringstream in(t); eou::io::read_survey_csv(in, "f.csv"); }},
        {"ipm_yaml", [](const std::string& t) { eou::io::load_ipm_yaml_string(t, "f.yaml"); }},
        {"tolerance", [](const std::string& t) { eou::parse_tolerance(t); }},
        {"datasheet_yaml",
         [](const std::string& t) { eou::datasheet_to_ipm_yaml(eou::io::load_datasheet_yaml_string(t, "f.yaml")); }},
        {"iscwsa_json", [](const std::string& t) { eou::io::load_iscwsa_json_string(t, "f.json"); }},
        {"compass_ipm", [](const std::string& t) { eou::io::load_compass_ipm_string(t, "f.ipm"); }},
        {"inclinometer", [](const std::string& t) { std::istringstream in(t); eou::io::read_inclinometer_log(in, "f.csv"); }},
        {"program_yaml", [](const std::string& t) { eou::io::read_program_string(t, "f.yaml", "dir"); }},
        {"ekf_scenario", [](const std::string& t) { eou::io::read_ekf_scenario_string(t, "f.yaml"); }},
        {"sensor_log",
         [](const std::string& t) {
             if (t.empty()) return;
             const auto mode = static_cast<unsigned char>(t[0]);
             std::istringstream in(t.substr(1));
             if (mode & 1) {
                 eou::io::read_calibration_log(in, "f.csv");
             } else {
                 eou::io::SensorLogOptions o;
                 if (mode & 2) o.rate_hz = 1.0 + (mode >> 2);
                 eou::io::read_sensor_log(in, "f.csv", o);
             }
         }},
    };
    return r;
}

TEST(FuzzRegression, EveryKeptInputIsAcceptedOrACleanError) {
    const fs::path root = eou::test::source_path("tests/data/fuzz");
    std::size_t files = 0;
    for (const auto& dir : fs::directory_iterator(root)) {
        if (!dir.is_directory()) continue;
        const auto it = readers().find(dir.path().filename().string());
        ASSERT_NE(it, readers().end()) << "no reader for " << dir.path();
        for (const auto& f : fs::directory_iterator(dir.path())) {
            const std::string text = eou::test::read_file(f.path().string());
            ++files;
            try {
                it->second(text);
            } catch (const eou::Error& e) {
                EXPECT_NE(std::string(e.what()), "") << f.path();
            } catch (const std::exception& e) {
                ADD_FAILURE() << f.path() << ": not an eou::Error: " << e.what();
            }
        }
    }
    RecordProperty("inputs", static_cast<int>(files));
}

} // namespace
