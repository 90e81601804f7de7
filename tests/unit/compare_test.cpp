// eou compare: rows equal eou run; verdict at, just below and just above a limit;
// depth-proportional limits; malformed tolerances exit 2.
#include "eou/compare.hpp"
#include "eou/error.hpp"
#include "eou/run.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace {

using eou::test::source_path;

eou::Survey survey(const std::string& rel) {
    std::ifstream none;
    return eou::io::read_survey_csv_file(source_path(rel), none, {}).survey;
}

TEST(Compare, RowEqualsEouRun) {
    const std::string model = source_path("models/stim300.yaml"), sv = source_path("surveys/thesis-wellbore-2.csv");
    const auto run = eou::test::run_cli({"run", "--model", model, "--survey", sv, "--sigma", "2"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto cmp = eou::test::run_cli({"compare", "--model", model, "--survey", sv, "--tolerance", "h=5cm",
                                       "--policy", "capability"});
    ASSERT_EQ(cmp.exit_code, 0) << cmp.err;
    auto last_data_line = [](const std::string& text) {
        std::istringstream is(text);
        std::string line, last;
        while (std::getline(is, line))
            if (!line.empty() && line[0] != '#') last = line;
        return last;
    };
    auto fields = [](const std::string& l) {
        std::vector<std::string> f;
        std::stringstream ss(l);
        std::string x;
        while (std::getline(ss, x, ',')) f.push_back(x);
        return f;
    };
    const auto r = fields(last_data_line(run.out));
    const auto c = fields(last_data_line(cmp.out));
    ASSERT_GE(r.size(), 16u);
    ASSERT_GE(c.size(), 7u);
    // run: md,...,sigma_n(12),sigma_e(13),sigma_v(14),horiz_major(15); compare: td,n,e,tvd,horiz.
    EXPECT_EQ(c[2], r[0]);
    EXPECT_EQ(c[3], r[12]);
    EXPECT_EQ(c[4], r[13]);
    EXPECT_EQ(c[5], r[14]);
    EXPECT_EQ(c[6], r[15]);
}

TEST(Compare, VerdictAtBelowAboveLimit) {
    const auto m = eou::io::load_ipm_yaml_file(source_path("models/vn-100t.yaml"));
    const auto s = survey("surveys/thesis-wellbore-1.csv");
    eou::CompareOptions o;
    o.policy = eou::TolerancePolicy::Capability; // K sigma at the limit (as-built adds the offset)
    const auto base = eou::compare_one(m, s, {eou::parse_tolerance("h=100m")}, o);
    // The horizontal semi-major grows with depth here, so the worst station is TD.
    const double h = base.horiz;
    for (const auto& [factor, pass] : {std::pair{1.0, true}, {1.0 - 1e-9, false}, {1.0 + 1e-9, true}}) {
        eou::Tolerance t = eou::parse_tolerance("h=1m");
        t.absolute_m = h * factor;
        const auto r = eou::compare_one(m, s, {t}, o);
        EXPECT_EQ(r.pass, pass) << factor;
        EXPECT_NEAR(r.worst, 1.0 / factor, 1e-12);
        if (!pass) {
            EXPECT_EQ(*r.first_exceeded_md, s.md.back());
        }
    }
    // Depth-proportional: limit MD/75 at every station.
    const auto r = eou::compare_one(m, s, {eou::parse_tolerance("h=1:75")}, o);
    EXPECT_NEAR(r.worst >= h / (s.md.back() / 75.0) ? 1.0 : 0.0, 1.0, 0.0);
    // Axis metric is never stricter than the semi-major one.
    o.metric = eou::HorizontalMetric::Axis;
    const auto ra = eou::compare_one(m, s, {eou::parse_tolerance("h=1:75")}, o);
    EXPECT_LE(ra.worst, r.worst + 1e-15);
}

TEST(Compare, CliExitCodes) {
    const std::string model = source_path("models/mpu6500.yaml"), sv = source_path("surveys/thesis-wellbore-1.csv");
    EXPECT_EQ(eou::test::run_cli({"compare", "--model", model, "--survey", sv, "--tolerance", "h=5cm"}).exit_code, 1);
    EXPECT_EQ(eou::test::run_cli({"compare", "--model", model, "--survey", sv, "--tolerance", "h=50m"}).exit_code, 0);
    const auto bad = eou::test::run_cli({"compare", "--model", model, "--survey", sv, "--tolerance", "h=5 furlongs"});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("expected AXIS=LIMIT"), std::string::npos) << bad.err;
}

// A survey's own warning (a course longer than 100 ft) is given once, not once per model.
TEST(Compare, SurveyWarningOncePerSurvey) {
    const std::string sv = eou::test::scratch_dir() + "long-course.csv";
    eou::test::write_file(sv, "md,inc,azi\n0,0,0\n300,10,20\n");
    const auto cmp = eou::test::run_cli(
        {"compare", "--model", source_path("models/iscwsa-mwd-rev5.yaml"), "--model",
         source_path("models/iscwsa-mwd-rev4.yaml"), "--survey", sv, "--btotal", "50000", "--dip",
         "72", "--declination", "0", "--tolerance", "h=50m"});
    ASSERT_EQ(cmp.exit_code, 0) << cmp.err;
    const std::string w = "longer than 30.48 m";
    const std::size_t first = cmp.err.find(w);
    ASSERT_NE(first, std::string::npos) << cmp.err;
    EXPECT_EQ(cmp.err.find(w, first + 1), std::string::npos) << cmp.err;
}

} // namespace

// A survey without stations is refused by name wherever a well is run chunk by chunk over it
// (SurveyStations: compare, report, overlap, end_position), not propagated into empty output.
TEST(Compare, SurveyWithoutStationsIsAnInputError) {
    const eou::ToolModel m = eou::io::load_ipm_yaml_file(source_path("models/stim300.yaml"));
    eou::Survey empty;
    empty.source = "empty.csv";
    for (const auto& call : std::vector<std::function<void()>>{
             [&] { (void)eou::compare_one(m, empty, {eou::parse_tolerance("h=1:75")}, {}); },
             [&] { (void)eou::end_position(eou::WellTools(m), empty, {}); },
             [&] { eou::SurveyStations s(empty); }}) {
        try {
            call();
            ADD_FAILURE() << "an empty survey was accepted";
        } catch (const eou::InputError& e) {
            EXPECT_NE(std::string(e.what()).find("empty.csv: the survey has no stations"),
                      std::string::npos)
                << e.what();
        }
    }
}
