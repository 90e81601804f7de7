// Tolerance specs: parsing, limits and utilisation, hand-computed values.
#include "eou/error.hpp"
#include "eou/tolerance.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace {

using eou::ToleranceAxis;

struct Case {
    const char* spec;
    ToleranceAxis axis;
    bool proportional;
    double value; // absolute m, or fraction
};

TEST(Tolerance, ParsesAbsoluteAndProportional) {
    const Case cases[] = {
        {"h=5cm", ToleranceAxis::Horizontal, false, 0.05},
        {"h=0.05m", ToleranceAxis::Horizontal, false, 0.05},
        {"n=2in", ToleranceAxis::North, false, 0.0508},   // 2 x 0.0254 m exactly
        {"e=50mm", ToleranceAxis::East, false, 0.05},
        {"tvd=10cm", ToleranceAxis::Tvd, false, 0.10},
        {"TVD = 1ft", ToleranceAxis::Tvd, false, 0.3048},
        {"h=1:75", ToleranceAxis::Horizontal, true, 1.0 / 75.0},
        {"h=1:200", ToleranceAxis::Horizontal, true, 0.005},
        {"tvd=0.5%", ToleranceAxis::Tvd, true, 0.005},
        {" e = 1e-1m ", ToleranceAxis::East, false, 0.1},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.spec);
        const auto t = eou::parse_tolerance(c.spec);
        EXPECT_EQ(t.axis, c.axis);
        EXPECT_EQ(t.proportional, c.proportional);
        // 1e-15 relative: one rounding of a decimal literal times an exact factor.
        EXPECT_NEAR(c.proportional ? t.fraction : t.absolute_m, c.value, 1e-15 * c.value);
    }
}

TEST(Tolerance, LimitAndUtilisation) {
    const auto abs = eou::parse_tolerance("h=5cm");
    EXPECT_DOUBLE_EQ(eou::limit_at(abs, 1000.0), 0.05);
    EXPECT_DOUBLE_EQ(eou::utilisation(abs, 10.0, 0.025), 0.5);
    const auto prop = eou::parse_tolerance("h=1:75");
    EXPECT_DOUBLE_EQ(eou::limit_at(prop, 150.0), 2.0);   // 150/75
    EXPECT_DOUBLE_EQ(eou::utilisation(prop, 150.0, 3.0), 1.5);
    EXPECT_EQ(eou::utilisation(prop, 0.0, 0.0), 0.0);     // tie-on: nothing to judge
    EXPECT_TRUE(std::isinf(eou::utilisation(prop, 0.0, 1e-9)));
    const auto pct = eou::parse_tolerance("tvd=0.5%");
    EXPECT_DOUBLE_EQ(eou::limit_at(pct, 20.0), 0.1);
}

TEST(Tolerance, RejectsMalformed) {
    for (const char* bad : {"", "h", "h=", "x=5cm", "h=5", "h=5furlong", "h=-5cm", "h=0cm",
                            "h=1:0", "h=a:75", "h=1:75:2", "h=cm", "h=5e", "h=%"}) {
        SCOPED_TRACE(bad);
        try {
            eou::parse_tolerance(bad);
            ADD_FAILURE() << "accepted";
        } catch (const eou::Error& e) {
            EXPECT_NE(std::string(e.what()).find("expected AXIS=LIMIT"), std::string::npos);
        }
    }
}

// A design trajectory is interpolated by minimum curvature: a quarter circle from vertical to
// horizontal (MD 0 -> 100 m, azimuth 0) has radius R = 100 / (pi/2); at MD 50 the design is at
// inclination 45 deg, north R (1 - cos 45 deg) exactly.
TEST(ToleranceDesign, MinimumCurvatureInterpolationOnAnArc) {
    const double pi = std::acos(-1.0), r = 100.0 / (pi / 2);
    const auto d = eou::design_trajectory({0, 100}, {0, pi / 2}, {0, 0}, "arc");
    double n = 0, e = 0;
    d.position_at(50, n, e);
    EXPECT_NEAR(n, r * (1 - std::cos(pi / 4)), 1e-12);
    EXPECT_NEAR(e, 0.0, 1e-15);
    d.position_at(100, n, e);
    EXPECT_NEAR(n, r, 1e-12);
    // Below the last station: straight on along its direction (horizontal, north).
    d.position_at(110, n, e);
    EXPECT_NEAR(n, r + 10, 1e-12);
}

// As built, the deviation is head offset + station position - design position; with a head
// offset of (0.03, 0.04) m on a vertical design the offset is 0.05 m and h adds K * semi-major.
TEST(ToleranceDesign, HeadOffsetIsPartOfTheDeviation) {
    eou::StationRow r;
    r.md = 10;
    r.k_sigma.horizontal.major = 0.01;
    eou::ToleranceCheck as_built({eou::parse_tolerance("h=10cm")},
                                 {eou::TolerancePolicy::AsBuilt, eou::HorizontalMetric::SemiMajor},
                                 eou::vertical_design(0.03, 0.04));
    as_built.add(r);
    EXPECT_NEAR(as_built.worst(), (0.05 + 0.01) / 0.10, 1e-15);
    eou::ToleranceCheck capability({eou::parse_tolerance("h=10cm")},
                                   {eou::TolerancePolicy::Capability, eou::HorizontalMetric::SemiMajor},
                                   eou::vertical_design(0.03, 0.04));
    capability.add(r);
    EXPECT_NEAR(capability.worst(), 0.01 / 0.10, 1e-15);
}

std::vector<std::string> data_rows(const std::string& csv) {
    std::vector<std::string> rows;
    std::istringstream is(csv);
    for (std::string l; std::getline(is, l);)
        if (!l.empty() && l[0] != '#') rows.push_back(l);
    return rows;
}

std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
}

// The same measured hole and tolerance under the same policy gets the same verdict from
// compare, report, overlap and batch: a column leaning 1:56 fails h=1:75 as built (the default)
// and passes as a capability question (the probe's K sigma is ~3 mm).
TEST(ToleranceDesign, SameVerdictInEveryCommand) {
    namespace fs = std::filesystem;
    using eou::test::run_cli;
    const std::string hole = eou::test::source_path("tests/data/tolerance/column-1in56.csv");
    const std::string model = eou::test::source_path("models/rst-inclinometer-probe.yaml");
    const std::string dir = eou::test::temp_dir();
    fs::create_directories(dir + "/holes");
    fs::copy_file(hole, dir + "/holes/c7.csv");
    for (const std::string policy : {"as-built", "capability"}) {
        const bool pass = policy == "capability";
        const int exit = pass ? 0 : 1;
        const std::string verdict = pass ? "PASS" : "FAIL";
        SCOPED_TRACE(policy);
        const auto cmp = run_cli({"compare", "-m", model, "-s", hole, "-t", "h=1:75", "--policy", policy});
        EXPECT_EQ(cmp.exit_code, exit) << cmp.err;
        const auto crow = fields(data_rows(cmp.out).at(1));
        EXPECT_EQ(crow.at(10), verdict);
        EXPECT_EQ(crow.at(11), policy);
        const auto rep = run_cli({"report", "-m", model, "-s", hole, "-t", "h=1:75", "--policy",
                                  policy, "--date", "D", "-o", dir + "/r-" + policy + ".md"});
        EXPECT_EQ(rep.exit_code, exit) << rep.err;
        const std::string md = eou::test::read_file(dir + "/r-" + policy + ".md");
        EXPECT_NE(md.find("verdict (" + policy + ")"), std::string::npos);
        EXPECT_NE(md.find("| " + verdict + " |"), std::string::npos) << md;
        const auto ov = run_cli({"overlap", "-m", model, "-s", hole, "-s", hole, "--spacing", "0.5m",
                                 "--diameter", "0.88m", "--min-overlap", "0.1m", "-t", "h=1:75",
                                 "--policy", policy});
        EXPECT_EQ(ov.exit_code, exit) << ov.err;
        EXPECT_NE(ov.out.find("column 1 tolerances (" + policy + "): " + verdict), std::string::npos)
            << ov.out;
        const auto bat = run_cli({"batch", dir + "/holes", "-d", dir + "/out-" + policy, "-m", model,
                                  "-t", "h=1:75", "--policy", policy});
        EXPECT_EQ(bat.exit_code, exit) << bat.err;
        const std::string summary = eou::test::read_file(dir + "/out-" + policy + "/summary.csv");
        const auto srow = fields(data_rows(summary).at(1));
        EXPECT_EQ(srow.at(13), pass ? "pass" : "FAIL");
        EXPECT_EQ(srow.at(14), policy);
        // The same worst utilisation (batch prints 6 significant digits).
        EXPECT_NEAR(std::stod(srow.at(11)), std::stod(crow.at(7)), 1e-5 * std::stod(crow.at(7)));
    }
}

// Judged against its own trajectory as the design, a hole deviates by nothing: as built equals
// capability exactly. A head offset on a vertical hole is judged as the deviation.
TEST(ToleranceDesign, CompareDesignAndHeadOffset) {
    using eou::test::run_cli;
    const std::string hole = eou::test::source_path("tests/data/tolerance/column-1in56.csv");
    const std::string model = eou::test::source_path("models/rst-inclinometer-probe.yaml");
    const auto own = run_cli({"compare", "-m", model, "-s", hole, "-t", "h=1:75", "--design", hole});
    ASSERT_EQ(own.exit_code, 0) << own.err;
    const auto cap = run_cli({"compare", "-m", model, "-s", hole, "-t", "h=1:75", "--policy", "capability"});
    EXPECT_EQ(fields(data_rows(own.out).at(1)).at(7), fields(data_rows(cap.out).at(1)).at(7));
    EXPECT_NE(own.out.find("design trajectory " + hole), std::string::npos) << own.out;
    const std::string v = eou::test::source_path("tests/data/tolerance/vertical-20m.csv");
    const auto off = run_cli({"compare", "-m", model, "-s", v, "-t", "h=5cm", "--head-offset", "0.03,0.041"});
    EXPECT_EQ(off.exit_code, 1) << off.err; // offset 0.0508 m > 5 cm at the head already
    EXPECT_EQ(fields(data_rows(off.out).at(1)).at(9), "0");
    const auto bad = run_cli({"compare", "-m", model, "-s", v, "-t", "h=5cm", "--head-offset", "3"});
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("expected NORTH,EAST"), std::string::npos) << bad.err;
}

} // namespace
