// Station validity flags (src/eou/validity.hpp, docs/gyro-model.md §6) on hand-made stations.
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/run.hpp"
#include "eou/tolerance.hpp"
#include "eou/units.hpp"
#include "eou/validity.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace {

using eou::units::kDeg;

eou::ToolModel model_file(const std::string& rel) {
    return eou::io::load_ipm_yaml_file(eou::test::source_path(rel));
}

eou::ToolModel model_yaml(const std::string& params, const std::string& terms) {
    return eou::io::load_ipm_yaml_string(
        "ipm_format: 1\nmodel: {id: T, short_name: t, framework: Other}\nparameters:\n" + params +
            "terms:\n" + terms,
        "t.yaml");
}

} // namespace

TEST(Validity, NamesJoinTheRules) {
    EXPECT_EQ(eou::ValidityCheck::names(0), "");
    EXPECT_EQ(eou::ValidityCheck::names(eou::kValidityIncRange), "inc-range");
    EXPECT_EQ(eou::ValidityCheck::names(eou::kValidityIncRange | eou::kValidityXyGyrocompass |
                                        eou::kValidityGyroContinuous),
              "inc-range+xy-gyrocompass+gyro-continuous");
}

TEST(Validity, StationaryXyGyroNearHorizontal) {
    // OWSG GYRO-NS: valid 0..89°, xy gyrocompassing at every inclination.
    const eou::ValidityCheck v(model_file("models/owsg-gyro-ns.yaml"));
    EXPECT_EQ(v.flags(1, 0, 45 * kDeg), 0);
    EXPECT_EQ(v.flags(1, 0, 88.9 * kDeg), 0);
    EXPECT_EQ(v.flags(1, 0, 89.0 * kDeg), 0); // the bound itself is inside
    EXPECT_EQ(v.flags(1, 0, 89.05 * kDeg), eou::kValidityIncRange | eou::kValidityXyGyrocompass);
    EXPECT_EQ(v.flags(1, 0, 90 * kDeg), eou::kValidityIncRange | eou::kValidityXyGyrocompass);
    EXPECT_EQ(v.flags(1, 0, 95 * kDeg), eou::kValidityIncRange);
    // The tie-on is excepted from the range rule (docs/ipm-yaml.md §11 rule 5), not from the
    // gyrocompassing singularity.
    EXPECT_EQ(v.flags(0, 90 * kDeg, 90 * kDeg), eou::kValidityXyGyrocompass);
    EXPECT_NE(v.rule_text(eou::kValidityIncRange).find("0 to 89 deg"), std::string::npos)
        << v.rule_text(eou::kValidityIncRange);
}

TEST(Validity, XyGyrocompassRuleWithoutARange) {
    // A model that declares 0..180° still cannot gyrocompass with xy gyros at 90°; an xyz tool can.
    const std::string params = "  inc_max: {value: 180, unit: deg}\n";
    const auto xy = model_yaml(params, "  - {code: GXY-B1, weighting: GXY-B1, magnitude: 0.1, unit: deg/hr, propagation: S}\n");
    const auto xyz = model_yaml(params, "  - {code: GXYZ-XYB1, weighting: GXYZ-XYB1, magnitude: 0.1, unit: deg/hr, propagation: S}\n");
    EXPECT_EQ(eou::ValidityCheck(xy).flags(3, 0, 90.5 * kDeg), eou::kValidityXyGyrocompass);
    EXPECT_EQ(eou::ValidityCheck(xy).flags(3, 0, 88.9 * kDeg), 0);
    EXPECT_EQ(eou::ValidityCheck(xy).flags(3, 0, 91.1 * kDeg), 0);
    EXPECT_EQ(eou::ValidityCheck(xyz).flags(3, 0, 90 * kDeg), 0);
    // Restricted by active_inc: a term switched off above 60° is not in use at 90°.
    const auto gated = model_yaml(params, "  - {code: GXY-B1, weighting: GXY-B1, magnitude: 0.1, unit: deg/hr, propagation: S, active_inc: {max: {value: 60, unit: deg}}}\n");
    EXPECT_EQ(eou::ValidityCheck(gated).flags(3, 0, 90 * kDeg), 0);
}

TEST(Validity, HybridToolFreezesItsGyrocompassTerms) {
    // GYRO-NS-CT: static terms stop at 15° (frozen above), continuous mode up to 150°.
    const eou::ValidityCheck v(model_file("models/owsg-gyro-ns-ct.yaml"));
    EXPECT_EQ(v.flags(5, 89 * kDeg, 90 * kDeg), 0);
    EXPECT_EQ(v.flags(5, 10 * kDeg, 14 * kDeg), 0);
    EXPECT_EQ(v.flags(5, 140 * kDeg, 149 * kDeg), 0);
    EXPECT_EQ(v.flags(5, 149 * kDeg, 151 * kDeg), eou::kValidityIncRange | eou::kValidityGyroContinuous);
}

TEST(Validity, ContinuousXyAndZFactors) {
    const auto xy = model_yaml("  gyro: {configuration: xy, mode: continuous, running_speed: {value: 1000, unit: m/hr}}\n",
                               "  - {code: GXY-GD, recurrence: {type: drift, factor: xy}, magnitude: 0.5, unit: deg/hr, propagation: S}\n");
    const eou::ValidityCheck vxy(xy);
    EXPECT_EQ(vxy.flags(1, 0, 1 * kDeg), eou::kValidityGyroContinuous); // Ī = 0.5°
    EXPECT_EQ(vxy.flags(1, 1 * kDeg, 3 * kDeg), 0);                      // Ī = 2°
    EXPECT_EQ(vxy.flags(0, 0, 0), 0);                                    // nothing accumulates at k = 0
    const auto z = model_yaml("  gyro: {configuration: z, mode: continuous, running_speed: {value: 1000, unit: m/hr}}\n",
                              "  - {code: GZ-GD, recurrence: {type: drift, factor: z}, magnitude: 0.5, unit: deg/hr, propagation: S}\n");
    const eou::ValidityCheck vz(z);
    EXPECT_EQ(vz.flags(1, 0, 1 * kDeg), 0);
    EXPECT_EQ(vz.flags(1, 89.5 * kDeg, 90 * kDeg), eou::kValidityGyroContinuous);
}

TEST(Validity, StationValidityOfAWell) {
    eou::WellGeometry g;
    g.md = {0, 30, 60, 90};
    g.inc = {88 * kDeg, 88.5 * kDeg, 90 * kDeg, 92 * kDeg};
    g.azi = {0, 0, 0, 0};
    g.tvd = {0, 1, 2, 3};
    const auto f = eou::station_validity(model_file("models/owsg-gyro-mwd.yaml"), g);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0], 0);
    EXPECT_EQ(f[1], 0);
    EXPECT_EQ(f[2], eou::kValidityIncRange | eou::kValidityXyGyrocompass);
    EXPECT_EQ(f[3], eou::kValidityIncRange);
}

// The rows of the library façade carry the flags `eou run` writes in its flags column (one
// rule set for run, compare, report and batch), and a tolerance check fails on any station
// outside validity however small its utilisation.
TEST(Validity, RowsCarryTheFlagsAndFailTheToleranceCheck) {
    const std::string survey = "md,inc,azi\n0,0,0\n300,0,0\n600,30,45\n900,60,45\n1200,88,45\n"
                               "1230,89.5,45\n1260,90,45\n1290,90,45\n";
    std::istringstream in(survey);
    const eou::Survey s = eou::io::read_survey_csv(in, "hi.csv").survey;
    eou::RunSettings rs;
    rs.cli.latitude = 60 * kDeg;
    rs.cli.gravity = 9.80665;
    const eou::ToolModel m = model_file("models/owsg-gyro-ns.yaml");
    const eou::WellResult w = eou::run_well(eou::WellTools(m), s, rs);
    const auto cli = eou::test::run_cli({"run", "--model", "models/owsg-gyro-ns.yaml", "--survey",
                                         "-", "--latitude", "60", "--gravity", "9.80665"},
                                        survey);
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    std::vector<std::string> flags;
    std::istringstream out(cli.out);
    bool columns = false;
    for (std::string line; std::getline(out, line);) {
        if (line.empty() || line[0] == '#') continue;
        if (!columns) {
            columns = true;
            continue;
        }
        flags.push_back(line.substr(line.rfind(',') + 1));
    }
    ASSERT_EQ(flags.size(), w.rows.size());
    std::size_t outside = 0;
    for (std::size_t k = 0; k < w.rows.size(); ++k) {
        EXPECT_EQ(eou::ValidityCheck::names(w.rows[k].validity), flags[k]) << "station " << k;
        outside += w.rows[k].validity != 0;
    }
    EXPECT_EQ(outside, 3u); // 89.5, 90, 90 deg: above inc_max 89 and within 1 deg of horizontal
    // A limit no station comes near (utilisation < 1e-30): the verdict still fails.
    eou::ToleranceCheck check({eou::parse_tolerance("h=1e30m")},
                              {eou::TolerancePolicy::Capability, eou::HorizontalMetric::SemiMajor});
    for (const auto& r : w.rows) check.add(r);
    EXPECT_FALSE(check.first_exceeded_md().has_value());
    EXPECT_FALSE(check.pass());
    EXPECT_EQ(check.outside_validity(), 3u);
    ASSERT_TRUE(check.first_outside_md().has_value());
    EXPECT_EQ(*check.first_outside_md(), 1230.0);
    EXPECT_EQ(eou::ValidityCheck::names(check.outside_flags()), "inc-range+xy-gyrocompass");
    // The same rows inside validity pass.
    eou::ToleranceCheck first5(
        {eou::parse_tolerance("h=1e30m")},
        {eou::TolerancePolicy::Capability, eou::HorizontalMetric::SemiMajor});
    for (std::size_t k = 0; k < 5; ++k) first5.add(w.rows[k]);
    EXPECT_TRUE(first5.pass());
}
