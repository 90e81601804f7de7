// Inputs that are legal but nearly certainly wrong give a warning on stderr (never silence, never
// a refusal): a listed TVD that MD and inclination contradict, a depth-unit suffix that the
// depth unit in force contradicts, a dead (constant) sensor axis in a calibration recording.
// The shipped surveys and the thesis recording stay free of these warnings. Messages that echo
// user text are one line each.
#include "test_util.hpp"

#include "eou/io/table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

using eou::test::run_cli;
using eou::test::source_path;

const std::vector<std::string> kWell = {"--gravity",  "9.80665", "--btotal",      "50000",
                                        "--dip",      "72",      "--declination", "0",
                                        "--latitude", "60"};

eou::test::CliResult run_on(const std::string &csv, std::vector<std::string> extra = {}) {
    const std::string path = eou::test::temp_dir() + "/s.csv";
    eou::test::write_file(path, csv);
    std::vector<std::string> a{"run", "-m", source_path("models/iscwsa-mwd-rev5.yaml"), "-s", path};
    a.insert(a.end(), kWell.begin(), kWell.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return run_cli(a);
}

TEST(SuspiciousInput, ListedTvdThatMdContradictsIsWarned) {
    struct Case {
        const char *what;
        const char *csv;
        const char *line;
    };
    const Case bad[] = {
        {"TVD > MD over a course", "md,inc,azi,tvd\n0,0,0,0\n30,10,0,29.9\n60,20,0,70\n",
         "s.csv:4:"},
        {"TVD > MD at the tie-on", "md,inc,azi,tvd\n100,0,0,130\n130,5,0,160\n", "s.csv:2:"},
        {"TVD falls, hole down", "md,inc,azi,tvd\n0,0,0,0\n30,10,0,29.8\n60,20,0,20\n", "s.csv:4:"},
        {"TVD in feet, MD in m", "md,inc,azi,tvd\n0,0,0,0\n30,0,0,98.4\n60,0,0,196.9\n",
         "s.csv:3:"},
    };
    for (const auto &c : bad) {
        const auto r = run_on(c.csv);
        EXPECT_EQ(r.exit_code, 0) << c.what << "\n" << r.err;
        EXPECT_NE(r.err.find(std::string("/") + c.line + " "), std::string::npos) << c.what << "\n"
                                                                                  << r.err;
        EXPECT_NE(r.err.find("listed TVD disagrees with MD and inclination"), std::string::npos)
            << c.what << "\n"
            << r.err;
    }
    // Consistent TVDs (rounded to 0.01 m, as the ISCWSA workbooks list them) and an upward
    // (inc > 90) course whose TVD legitimately falls: no warning.
    const auto ok = run_on("md,inc,azi,tvd\n0,0,0,0\n30,0,0,30\n60,10,0,59.85\n");
    // A suffixed TVD column is converted by its own unit: tvd_ft beside md_m is consistent.
    const auto ft = run_on("md_m,inc,azi,tvd_ft\n0,0,0,0\n30,0,0,98.43\n60,0,0,196.85\n");
    EXPECT_EQ(ft.err.find("TVD"), std::string::npos) << ft.err;
    EXPECT_EQ(ok.err.find("TVD"), std::string::npos) << ok.err;
    const auto up = run_on("md,inc,azi,tvd\n0,0,0,0\n30,0,0,30\n60,0,0,60\n90,90,0,79.1\n"
                           "120,100,0,76.49\n");
    EXPECT_EQ(up.err.find("listed TVD"), std::string::npos) << up.err;
    for (const char *s : {"surveys/iscwsa-1.csv", "surveys/iscwsa-2.csv"}) {
        const auto r = run_cli(
            {"run", "-m", source_path("models/iscwsa-mwd-rev5.yaml"), "-s", source_path(s)});
        EXPECT_EQ(r.err.find("listed TVD"), std::string::npos) << s << "\n" << r.err;
    }
}

TEST(SuspiciousInput, UnitSuffixContradictedByTheDepthUnitIsWarned) {
    const std::string csv = "md_ft,inc,azi\n0,0,0\n30,10,0\n";
    auto r = run_on(csv, {"--depth-unit", "m"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("s.csv:1:1: column 'md_ft' is named in ft but its values are read in m "
                         "(--depth-unit m wins)"),
              std::string::npos)
        << r.err;
    r = run_on("# depth_unit: ft\nmd_m,inc,azi,tvd_m\n0,0,0,0\n30,0,0,30\n");
    EXPECT_NE(r.err.find("s.csv:2:1: column 'md_m' is named in m but its values are read in ft "
                         "('# depth_unit: ft' wins)"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("s.csv:2:4: column 'tvd_m'"), std::string::npos) << r.err;
    // Agreeing or absent suffixes, ft against usft: no warning.
    for (const auto &[text, unit] : std::vector<std::pair<std::string, std::string>>{
             {"md_ft,inc,azi\n0,0,0\n30,10,0\n", "usft"},
             {"md,inc,azi\n0,0,0\n30,10,0\n", "ft"},
             {"md_m,inc,azi\n0,0,0\n30,10,0\n", "m"}}) {
        r = run_on(text, {"--depth-unit", unit});
        EXPECT_EQ(r.err.find("is named in"), std::string::npos) << text << unit << "\n" << r.err;
    }
}

TEST(SuspiciousInput, DeadCalibrationAxisIsWarned) {
    const std::string dir = eou::test::temp_dir();
    const std::string good = source_path("tests/data/calibrate/thesis_table_III_1.csv");
    auto r = run_cli({"calibrate", "-i", good});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("dead"), std::string::npos) << r.err;
    // The gyro's z output stuck at 0 in every position (a disconnected axis).
    std::string text = eou::test::read_file(good), dead;
    for (std::size_t p = 0, e; p < text.size(); p = e + 1) {
        e = text.find('\n', p);
        std::string line = text.substr(p, e - p);
        if (line.rfind("gyro,", 0) == 0)
            line = line.substr(0, line.rfind(',') + 1) + "0";
        dead += line + "\n";
    }
    eou::test::write_file(dir + "/dead.csv", dead);
    r = run_cli({"calibrate", "-i", dir + "/dead.csv"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("eou: warning: " + dir +
                         "/dead.csv:13: gyro output z reads 0 in all 6 "
                         "rows: a dead or disconnected sensor axis?"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("accel output"), std::string::npos) << r.err;
}

} // namespace

namespace {

// Messages that echo user text stay one line each (io::line_safe): a file name holding a newline
// or an escape sequence cannot forge an "eou: error:" line or a finding of `eou model check`.
TEST(MessageEscaping, FileNamesInMessagesAreOneLine) {
    EXPECT_EQ(eou::io::line_safe("a\nb\r\x1b[31m\tc"), "a\\nb\\r\\x1b[31m\tc");
    EXPECT_EQ(eou::io::line_safe("plain/path name.yaml"), "plain/path name.yaml");
    const std::string dir = eou::test::temp_dir();
    const std::string good = dir + "/ok\nforged: [X] 0 finding(s).yaml";
    const std::string bad = dir + "/bad\neou: error: forged.yaml";
    eou::test::write_file(good, eou::test::read_file(source_path("models/iscwsa-mwd-rev5.yaml")));
    eou::test::write_file(bad,
                          eou::test::read_file(source_path("tests/cli/models/unknown-key.yaml")));
    auto r = run_cli({"model", "check", good});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("/ok\\nforged: [X] 0 finding(s).yaml: 0 finding(s)"), std::string::npos)
        << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    r = run_cli({"model", "hash", good});
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    r = run_cli({"model", "check", bad});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("/bad\\neou: error: forged.yaml:"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    // A warning naming the survey file.
    const std::string survey = dir + "/s\n.csv";
    eou::test::write_file(survey, "md_ft,inc,azi\n0,0,0\n30,10,0\n");
    r = run_cli({"run", "-m", source_path("models/iscwsa-mwd-rev5.yaml"), "-s", survey,
                 "--depth-unit", "m", "--gravity", "9.80665", "--btotal", "50000", "--dip", "72",
                 "--declination", "0"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("eou: warning: " + dir + "/s\\n.csv:1:1: column 'md_ft'"),
              std::string::npos)
        << r.err;
    for (std::size_t p = 0, e; (e = r.err.find('\n', p)) != std::string::npos; p = e + 1)
        EXPECT_EQ(r.err.compare(p, 5, "eou: "), 0) << "unmarked line in\n" << r.err;
}

} // namespace
