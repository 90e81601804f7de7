// Filtered-azimuth substitution (thesis §4.2.4) on a hand-checkable survey.
#include "test_util.hpp"

#include "eou/filtered_azimuth.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/propagate.hpp"
#include "eou/units.hpp"
#include "eou/well.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace eou;

namespace {

const char* kModel =
    "ipm_format: 1\nmodel: {id: T, short_name: T, framework: ISCWSA Rev4}\nterms:\n"
    "  - {code: DRIFT, weighting: AZ, magnitude: 5, unit: deg, propagation: S, replaced_by_filter: true}\n"
    "  - {code: XYM1, weighting: XYM1, magnitude: 0.1, unit: deg, propagation: S}\n";

// Horizontal hole due north, 10 m courses: (0, 0, 0), (10, 90, 0), (20, 90, 0).
// Azimuth weight q = l sinI = (0, 1, 0) east. Random term sigma s, Rev 4 half intervals:
// e_1 = s (5 + 5) m east, e*_2 = s 5 m east  =>  EE(K=2) = (10 s)^2 + (5 s)^2 = 125 s^2.
TEST(FilteredAzimuth, ReplacesFlaggedTermsByRandomAzimuth) {
    const ToolModel m = io::load_ipm_yaml_string(kModel, "inline.yaml");
    Survey s;
    s.source = "inline.csv";
    s.md = {0, 10, 20};
    s.inc = {0, 90 * units::kDeg, 90 * units::kDeg};
    s.azi = {0, 0, 0};
    s.line = {0, 0, 0};
    std::vector<std::string> replaced;
    const FilteredAzimuth f = parse_filtered_azimuth("0.25deg");
    EXPECT_NEAR(f.sigma, 0.25 * units::kDeg, 1e-15);
    const ToolModel fm = apply_filtered_azimuth(m, f, replaced);
    ASSERT_EQ(replaced, std::vector<std::string>{"DRIFT"});
    PreparedWell w = prepare_well(fm, s, {}, PositionMethod::MinimumCurvature);
    PropagationOptions o;
    o.per_term = true;
    const auto r = propagate(fm, w.geometry, w.params, o);
    ASSERT_EQ(r.term_codes, (std::vector<std::string>{"XYM1", "AZ-FILTERED"}));
    const double sg = 0.25 * units::kDeg;
    EXPECT_NEAR(r.per_term[1].at(2).ee, 125 * sg * sg, 1e-15);
    EXPECT_NEAR(r.per_term[1].at(1).ee, 25 * sg * sg, 1e-15);
    EXPECT_NEAR(r.per_term[1].at(2).nn, 0.0, 1e-18);
}

TEST(FilteredAzimuth, ModelWithoutGyroTermsIsAnError) {
    const ToolModel m = io::load_ipm_yaml_file(eou::test::source_path("models/iscwsa-mwd-rev4.yaml"));
    std::vector<std::string> replaced;
    EXPECT_THROW(apply_filtered_azimuth(m, parse_filtered_azimuth("0.25deg"), replaced), ModelError);
    EXPECT_THROW(parse_filtered_azimuth("-1deg"), Error);
    EXPECT_THROW(parse_filtered_azimuth("no-such-result.json"), Error);
}

TEST(FilteredAzimuth, CliHeaderSaysSo) {
    const std::string dir = eou::test::temp_dir();
    eou::test::write_file(dir + "/m.yaml", kModel);
    const auto r = eou::test::run_cli({"run", "--model", dir + "/m.yaml", "--survey", "-", "--filtered-azimuth", "0.25deg"},
                                      "md,inc,azi\n0,0,0\n10,90,0\n20,90,0\n");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("# filtered azimuth: DRIFT replaced by AZ-FILTERED, random, 1 sigma 0.25 deg"), std::string::npos) << r.out;
}

} // namespace

namespace {

// eou compare --filtered-azimuth ranks the filtered variant beside the unfiltered model; its
// row equals `eou run --filtered-azimuth` at TD.
TEST(FilteredAzimuth, CompareAddsFilteredRow) {
    const std::string dir = eou::test::temp_dir();
    eou::test::write_file(dir + "/m.yaml", kModel);
    eou::test::write_file(dir + "/s.csv", "md,inc,azi\n0,0,0\n10,90,0\n20,90,0\n");
    const auto r = eou::test::run_cli({"compare", "--model", dir + "/m.yaml", "--survey", dir + "/s.csv",
                                       "--tolerance", "h=1m", "--filtered-azimuth", "0.25deg",
                                       "--policy", "capability"});
    // The raw 5-degree drift fails 1 m at 2 sigma (lateral ~ 2 x 5 deg x 20 m); the filtered
    // 0.25-degree random term passes: exit 1, filtered row first (best first).
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.out.find("\nT (filtered 0.25deg),"), std::string::npos) << r.out; // short name
    EXPECT_NE(r.out.find("# model T (filtered 0.25deg): id T, from " + dir + "/m.yaml"), std::string::npos) << r.out;
    const auto run = eou::test::run_cli({"run", "--model", dir + "/m.yaml", "--survey", dir + "/s.csv",
                                         "--filtered-azimuth", "0.25deg"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    // sigma_e at TD from run (column 14) must appear in the filtered compare row as e.
    const std::string last = run.out.substr(run.out.rfind("\n20,") + 1);
    std::vector<std::string> f;
    std::string cur;
    for (char ch : last) {
        if (ch == ',' || ch == '\n') { f.push_back(cur); cur.clear(); } else cur += ch;
    }
    ASSERT_GT(f.size(), 14u);
    const std::string filtered_row = r.out.substr(r.out.find("\nT (filtered") + 1);
    EXPECT_NE(filtered_row.substr(0, filtered_row.find('\n')).find("PASS"), std::string::npos) << filtered_row;
    EXPECT_LT(r.out.find("\nT (filtered"), r.out.find("\nT,")) << r.out;
    EXPECT_NE(filtered_row.substr(0, filtered_row.find('\n')).find("," + f[13] + ","), std::string::npos)
        << "sigma_e " << f[13] << " not in " << filtered_row;
    const auto bad = eou::test::run_cli({"compare", "--model", "models/iscwsa-mwd-rev4.yaml", "--survey", dir + "/s.csv",
                                         "--tolerance", "h=1m", "--filtered-azimuth", "0.25deg", "--btotal", "50000",
                                         "--dip", "70", "--declination", "0"});
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

} // namespace
