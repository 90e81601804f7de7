// Minimum curvature and balanced tangential against hand-computed geometry (docs/error-model.md §1.3), the
// ISCWSA #1 listed TVD (docs/error-model.md §1.3: equals the minimum-curvature TVD rounded to 0.01 m), and
// azimuth wrapping (§1.4).
#include "test_util.hpp"

#include "eou/io/survey_csv.hpp"
#include "eou/survey.hpp"
#include "eou/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace eou;
constexpr double kDeg = units::kDeg;

TEST(Survey, WrapPi) {
    EXPECT_DOUBLE_EQ(wrap_pi(3 * units::kPi / 2), -units::kPi / 2);
    EXPECT_DOUBLE_EQ(wrap_pi(-units::kPi), -units::kPi);
    EXPECT_DOUBLE_EQ(wrap_two_pi(-units::kPi / 2), 3 * units::kPi / 2);
    EXPECT_DOUBLE_EQ(wrap_two_pi(2 * units::kPi), 0.0);
    // Values already in [0, 2 pi) come back as they are; -0 as +0 (its sign would reach atan2).
    EXPECT_EQ(wrap_two_pi(1.25), 1.25);
    EXPECT_FALSE(std::signbit(wrap_two_pi(-0.0)));
    EXPECT_FALSE(std::signbit(wrap_two_pi(0.0)));
}

// Zero dogleg: a straight line at I = 30, A = 60 over 100 m:
// N = 100 sin30 cos60 = 25, E = 100 sin30 sin60 = 43.30127019, TVD = 100 cos30 = 86.60254038.
TEST(MinimumCurvature, ZeroDoglegIsAStraightLine) {
    const auto p = compute_positions({0, 100}, {30 * kDeg, 30 * kDeg}, {60 * kDeg, 60 * kDeg},
                                     PositionMethod::MinimumCurvature);
    EXPECT_NEAR(p.north[1], 25.0, 1e-12);
    EXPECT_NEAR(p.east[1], 43.30127018922193, 1e-12);
    EXPECT_NEAR(p.tvd[1], 86.60254037844386, 1e-12);
    EXPECT_DOUBLE_EQ(ratio_factor(0.0), 1.0);
}

// A quarter circle of radius R = 100 m in the plane of azimuth 90: MD = R pi/2; the end point
// is exactly E = R, TVD = R (minimum curvature is exact on circular arcs).
TEST(MinimumCurvature, QuarterCircleIsExact) {
    const double R = 100, L = R * units::kPi / 2;
    const auto p = compute_positions({0, L}, {0, 90 * kDeg}, {90 * kDeg, 90 * kDeg},
                                     PositionMethod::MinimumCurvature);
    EXPECT_NEAR(p.north[1], 0.0, 1e-12);
    EXPECT_NEAR(p.east[1], 100.0, 1e-10);
    EXPECT_NEAR(p.tvd[1], 100.0, 1e-10);
    // Balanced tangential on the same interval: (L/2)(u0 + u1) = (78.5398, 78.5398).
    const auto b = compute_positions({0, L}, {0, 90 * kDeg}, {90 * kDeg, 90 * kDeg},
                                     PositionMethod::BalancedTangential);
    EXPECT_NEAR(b.east[1], L / 2, 1e-12);
    EXPECT_NEAR(b.tvd[1], L / 2, 1e-12);
}

// Dogleg in 3-D: I 10 -> 20, A 45 -> 90 over 30 m; beta by the haversine form equals
// acos(cos dI - sinI1 sinI2 (1 - cos dA)) = 0.2559924 rad (computed by hand with the cosine form, 7 digits).
TEST(MinimumCurvature, DoglegHaversineMatchesCosineForm) {
    const double b = dogleg(10 * kDeg, 45 * kDeg, 20 * kDeg, 90 * kDeg);
    const double c = std::acos(std::cos(10 * kDeg) -
                               std::sin(10 * kDeg) * std::sin(20 * kDeg) * (1 - std::cos(45 * kDeg)));
    EXPECT_NEAR(b, c, 1e-12);
    EXPECT_NEAR(b, 0.2559924, 5e-8);
    // Tiny doglegs use the series; it must join the closed form smoothly.
    EXPECT_NEAR(ratio_factor(0.99999e-4), ratio_factor(1.00001e-4), 1e-12);
}

TEST(MinimumCurvature, IscwsaWell1ListedTvdIsRoundedMinimumCurvature) {
    std::ifstream in(eou::test::source_path("tests/data/iscwsa/iscwsa1_wellpath.csv"));
    const auto r = io::read_survey_csv(in, "iscwsa1_wellpath.csv");
    const auto& s = r.survey;
    const auto p = compute_positions(s.md, s.inc, s.azi, PositionMethod::MinimumCurvature);
    ASSERT_EQ(s.tvd.size(), s.size());
    for (std::size_t k = 0; k < s.size(); ++k)
        EXPECT_LE(std::fabs(p.tvd[k] - s.tvd[k]), 0.005 + 1e-9) << "MD " << s.md[k];
}

// Near-reversal courses (dogleg → 180°). A circular arc of length L with dogleg β has the
// chord 2·(L/β)·sin(β/2) along the bisector of the two tangents (docs/error-model.md §1.3):
// closed form, evaluated here in long double from the geometry, not from the code's formula.
namespace {
struct Arc {
    double inc1, azi1, inc2, azi2; // rad
};
// The chord's direction is the bisector of t1 and t2, whose length 2·cos(β/2) → 0: a rounding
// of the input angles by ε moves it by ~ε/|t1 + t2| rad, so no double computation can beat
// chord·ε/|t1 + t2|. The tolerance is `tol_m` plus 16 times that conditioning bound.
void expect_chord(const Arc& a, double length, double beta, double tol_m) {
    const auto p = compute_positions({0, length}, {a.inc1, a.inc2}, {a.azi1, a.azi2},
                                     PositionMethod::MinimumCurvature);
    const long double chord = 2.0L * (length / (long double)beta) * std::sin(0.5L * beta);
    const long double t1[3] = {std::sin((long double)a.inc1) * std::cos((long double)a.azi1),
                               std::sin((long double)a.inc1) * std::sin((long double)a.azi1),
                               std::cos((long double)a.inc1)};
    const long double t2[3] = {std::sin((long double)a.inc2) * std::cos((long double)a.azi2),
                               std::sin((long double)a.inc2) * std::sin((long double)a.azi2),
                               std::cos((long double)a.inc2)};
    long double b[3], nb = 0;
    for (int i = 0; i < 3; ++i) {
        b[i] = t1[i] + t2[i];
        nb += b[i] * b[i];
    }
    nb = std::sqrt(nb);
    const double tol = tol_m + 16.0 * 2.2e-16 * static_cast<double>(chord / nb);
    const double got[3] = {p.north[1], p.east[1], p.tvd[1]};
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(got[i], static_cast<double>(chord * b[i] / nb), tol)
            << "component " << i << " at dogleg " << beta / kDeg << " deg";
}
} // namespace

TEST(MinimumCurvature, HorizontalTurnNearReversalKeepsItsChordAndTvd) {
    // Horizontal well turning from north by 180° − δ over 10 m: the path stays in the
    // horizontal plane (TVD change exactly 0) and ends on the circle of radius L/β.
    for (double dogleg_deg : {120.0, 171.0, 172.0, 179.9, 179.9999999}) {
        SCOPED_TRACE(dogleg_deg);
        const double beta = dogleg_deg * kDeg;
        expect_chord({90 * kDeg, 0, 90 * kDeg, beta}, 10.0, beta, 1e-12);
        const auto p = compute_positions({0, 10}, {90 * kDeg, 90 * kDeg}, {0, beta},
                                         PositionMethod::MinimumCurvature);
        // cos(90°) is 6e-17 in double, not 0, and the bisector amplifies it like any rounding
        // (see expect_chord): the TVD gain is below the conditioning bound (0.5 µm at
        // 179.9999999°, against 6.37 m before the chord form).
        const double chord = 2.0 * 10.0 / beta * std::sin(0.5 * beta);
        EXPECT_NEAR(p.tvd[1], 0.0, 1e-13 + 16.0 * 2.2e-16 * chord / (2.0 * std::cos(0.5 * beta)));
    }
}

TEST(MinimumCurvature, VerticalPlaneNearReversal) {
    // From vertical down to 180° − δ (nearly straight up), and opposite azimuths with
    // inclinations a and 180° − a − δ (dogleg a + b = 180° − δ in the plane of the two
    // azimuths): chord and direction from the closed form.
    for (double d : {1e-1, 1e-4, 1e-7}) {
        SCOPED_TRACE(d);
        const double beta = (180.0 - d) * kDeg;
        expect_chord({0, 30 * kDeg, (180 - d) * kDeg, 30 * kDeg}, 25.0, beta, 1e-11);
        const double a = 40 * kDeg;
        expect_chord({a, 70 * kDeg, 180 * kDeg - a - d * kDeg, 250 * kDeg}, 25.0, beta, 1e-11);
    }
}

TEST(MinimumCurvature, ExactReversalIsRefusedWithTheCourse) {
    try {
        compute_positions({0, 100, 110}, {90 * kDeg, 90 * kDeg, 90 * kDeg}, {0, 0, 180 * kDeg},
                          PositionMethod::MinimumCurvature);
        FAIL() << "a 180 deg dogleg was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("from MD 100 m to 110 m reverses"), std::string::npos)
            << e.what();
    }
    // Balanced tangential needs no direction of the arc: accepted.
    EXPECT_NO_THROW(compute_positions({0, 100, 110}, {90 * kDeg, 90 * kDeg, 90 * kDeg},
                                      {0, 0, 180 * kDeg}, PositionMethod::BalancedTangential));
}

// Unknown columns are named up to 20 times, like the row errors, then counted: a 10,000-column
// header gives 21 warnings, not 10,000 (a 2M-column header once gave 200 MB of stderr).
TEST(SurveyCsv, UnknownColumnWarningsAreCapped) {
    std::string text = "md,inc,azi";
    for (int i = 0; i < 10000; ++i) text += ",extra" + std::to_string(i);
    text += "\n0,0,0";
    for (int i = 0; i < 10000; ++i) text += ",1";
    text += "\n100,10,20";
    for (int i = 0; i < 10000; ++i) text += ",1";
    text += "\n";
    std::istringstream in(text);
    const auto r = io::read_survey_csv(in, "wide.csv");
    ASSERT_EQ(r.survey.size(), 2u);
    ASSERT_EQ(r.warnings.size(), 21u);
    EXPECT_EQ(r.warnings[0], "wide.csv:1: column 'extra0' is not used by eou (known columns: md, "
                             "inc, azi, tvd, time_s, leg)");
    EXPECT_NE(r.warnings[19].find("'extra19'"), std::string::npos);
    EXPECT_EQ(r.warnings[20], "wide.csv:1: and 9980 more columns not used by eou");
    // Up to the cap every column is named, with no summary line.
    std::istringstream few("md,inc,azi,a,b\n0,0,0,1,2\n");
    EXPECT_EQ(io::read_survey_csv(few, "few.csv").warnings.size(), 2u);
}

// A whole-file read keeps the header's has_leg_column with the leg values (set_legs_from_column
// and the Python module's eou.run of a program decide by it; docs/survey-program.md §3).
TEST(SurveyCsv, WholeReadKeepsTheLegColumnFlag) {
    std::istringstream with("md,inc,azi,leg\n0,0,0,gyro\n100,10,20,mwd\n");
    const auto r = io::read_survey_csv(with, "legs.csv");
    EXPECT_TRUE(r.survey.has_leg_column);
    ASSERT_EQ(r.survey.leg.size(), 2u);
    EXPECT_EQ(r.survey.leg[1], "mwd");
    std::istringstream without("md,inc,azi\n0,0,0\n100,10,20\n");
    EXPECT_FALSE(io::read_survey_csv(without, "plain.csv").survey.has_leg_column);
}

// '#' lines are comments anywhere (docs/cli.md, survey input): between rows and after the last
// one, as `eou survey` closes its table with its counts. A `# key: value` line below the header
// is kept in the metadata but sets no parameter (those are read above the header only).
TEST(SurveyCsv, CommentLinesBetweenAndAfterTheRows) {
    std::istringstream in("# latitude_deg: 60\nmd,inc,azi\n0,0,0\n# a note\n30,2,40\n"
                          "60,4,41\n# stations: 3 read, 0 failed QC\n# latitude_deg: 10\n");
    const auto r = io::read_survey_csv(in, "trailer.csv");
    ASSERT_EQ(r.survey.size(), 3u);
    EXPECT_DOUBLE_EQ(r.survey.md[2], 60.0);
    ASSERT_TRUE(r.survey.params.latitude.has_value());
    EXPECT_DOUBLE_EQ(*r.survey.params.latitude, 60 * units::kDeg);
    EXPECT_TRUE(r.warnings.empty());
    ASSERT_EQ(r.survey.metadata.size(), 3u);
    EXPECT_EQ(r.survey.metadata[1].first, "stations");
    EXPECT_EQ(r.survey.metadata[1].second, "3 read, 0 failed QC");
}

// Row-error policies of the streaming reader (survey_csv.hpp RowErrorPolicy): Collect reports
// every bad row together at the end; Stop throws at the first with its location, after the good
// rows before it were delivered; Skip reports each bad row and delivers every good one, the MD
// check continuing from the last good row.
TEST(SurveyCsv, RowErrorPolicies) {
    const std::string text = "md,inc,azi\n0,0,0\n10,1,2\n10,1,2\n20,x,2\n30,3,2\n";
    auto read_all = [&](io::SurveyReadOptions o, std::size_t& delivered) {
        std::istringstream in(text);
        io::SurveyCsvReader r(in, "s.csv", o);
        Survey s;
        delivered = 0;
        while (!r.done()) delivered += r.read(s, 1);
        return s;
    };
    std::size_t n = 0;
    try {
        read_all({}, n);
        FAIL() << "collect: no error";
    } catch (const InputErrors& e) {
        ASSERT_EQ(e.errors().size(), 2u);
        EXPECT_EQ(format_location(e.errors()[0].where()), "s.csv:4:1");
        EXPECT_EQ(format_location(e.errors()[1].where()), "s.csv:5:4");
    }
    io::SurveyReadOptions stop;
    stop.row_errors = io::RowErrorPolicy::Stop;
    std::size_t before = 0;
    {
        std::istringstream in(text);
        io::SurveyCsvReader r(in, "s.csv", stop);
        Survey s;
        try {
            while (!r.done()) before += r.read(s, 1);
            FAIL() << "stop: no error";
        } catch (const InputErrors& e) {
            ASSERT_EQ(e.errors().size(), 1u);
            EXPECT_EQ(format_location(e.errors()[0].where()), "s.csv:4:1");
        }
    }
    EXPECT_EQ(before, 2u);
    io::SurveyReadOptions skip;
    skip.row_errors = io::RowErrorPolicy::Skip;
    std::vector<std::string> skipped;
    skip.skipped = [&](const InputError& e) { skipped.push_back(format_location(e.where())); };
    const Survey s = read_all(skip, n);
    EXPECT_EQ(n, 3u);
    EXPECT_EQ(s.md, (std::vector<double>{0, 10, 30}));
    EXPECT_EQ(s.line, (std::vector<int>{2, 3, 6}));
    EXPECT_EQ(skipped, (std::vector<std::string>{"s.csv:4:1", "s.csv:5:4"}));
}

// Rows of every shape the reader meets: plain (read in place), with spaces, tabs, a '+', an
// exponent, quotes, a quoted delimiter in a column not read, CRLF and trailing blanks (the
// general path), and the errors of bad rows at the same line:col whichever path saw them first.
TEST(SurveyCsv, PlainAndUnusualRowsReadTheSameValues) {
    const std::string text = "md,inc,azi,note\r\n"
                             "0,0,0,tie-on\r\n"
                             " 10 ,\t1.5 , 20 ,x\r\n"
                             "+20,2,2.1e1,\r\n"
                             "\"30\",2.5,\"22\",\"a, b\"\r\n"
                             "40,3,23,plain\r\n"
                             "50 ,3.5,24 ,y \r\n";
    std::istringstream in(text);
    const auto r = io::read_survey_csv(in, "shapes.csv");
    const double md[] = {0, 10, 20, 30, 40, 50}, inc[] = {0, 1.5, 2, 2.5, 3, 3.5},
                 azi[] = {0, 20, 21, 22, 23, 24};
    ASSERT_EQ(r.survey.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_DOUBLE_EQ(r.survey.md[i], md[i]) << i;
        EXPECT_DOUBLE_EQ(r.survey.inc[i], inc[i] * kDeg) << i;
        EXPECT_DOUBLE_EQ(r.survey.azi[i], azi[i] * kDeg) << i;
        EXPECT_EQ(r.survey.line_of(i), static_cast<int>(i) + 2) << i;
    }
    // Bad rows: a number with text after it, an inclination out of range, MD not increasing,
    // a missing field, an infinite value; each named at its line and column.
    const std::string bad = "md,inc,azi\n0,0,0\n10,1x,2\n20,181,2\n0,1,2\n30,1\n40,inf,2\n";
    std::istringstream bin(bad);
    try {
        io::read_survey_csv(bin, "bad.csv");
        FAIL() << "no error";
    } catch (const InputErrors& e) {
        std::vector<std::string> where;
        for (const auto& err : e.errors()) where.push_back(format_location(err.where()));
        EXPECT_EQ(where, (std::vector<std::string>{"bad.csv:3:4", "bad.csv:4:4", "bad.csv:5:1",
                                                   "bad.csv:6:1", "bad.csv:7:4"}));
    }
}
