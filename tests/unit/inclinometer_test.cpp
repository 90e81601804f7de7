// Inclinometer log readers. Hand-made logs in tests/data/batch/ (README.md there);
// expected values computed by hand: interval k has sin I = |Δd|/L and azimuth atan2(ΔE, ΔN).
// Tolerances: 1e-12 rad / m -- the conversions are a few floating-point operations on exactly
// representable inputs, so only rounding remains.
#include "eou/io/inclinometer.hpp"

#include "eou/error.hpp"
#include "eou/inclinometer.hpp"
#include "eou/survey.hpp"
#include "eou/units.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace {

using eou::io::InclinometerLog;
using eou::io::LogFormat;
using eou::io::LogReadOptions;
using eou::io::read_inclinometer_log;
using eou::io::read_inclinometer_log_file;
constexpr double kDeg = eou::units::kDeg;
constexpr double kTol = 1e-12;

std::string data(const std::string& f) { return eou::test::source_path("tests/data/batch/" + f); }

// The input errors that `read` throws: those of an InputErrors, or the one InputError. The test
// fails (and the list is empty) when it throws none.
template <class Read> std::vector<eou::InputError> input_errors(Read&& read) {
    try {
        read();
    } catch (const eou::InputErrors& e) {
        return e.errors();
    } catch (const eou::InputError& e) {
        return {e};
    }
    ADD_FAILURE() << "no input error was thrown";
    return {};
}

bool has(const eou::InputError& e, const std::string& text) {
    return std::string(e.what()).find(text) != std::string::npos;
}

std::string meta_value(const InclinometerLog& log, const std::string& key) {
    for (const auto& [k, v] : log.survey.metadata)
        if (k == key) return v;
    return "<absent>";
}

// Hand values of disp_hand.csv: Δ(A,B) per interval in mm, L = 0.5 m.
struct Interval {
    double inc_sin, azi_deg;
};
const Interval kDispIntervals[] = {
    {0.0, 0.0},                          // (unused: index 0)
    {0.01, 0.0},                         // (+5, 0): north
    {std::sqrt(50.0) / 500.0, 45.0},     // (+5, +5): NE quadrant
    {std::sqrt(50.0) / 500.0, 135.0},    // (-5, +5): SE
    {std::sqrt(50.0) / 500.0, 225.0},    // (-5, -5): SW
    {std::sqrt(50.0) / 500.0, 315.0},    // (+5, -5): NW
    {0.0, 0.0},                          // (0, 0): vertical
    {0.01, 270.0},                       // (0, -5): west
};

void expect_disp_intervals(const InclinometerLog& log, double azimuth_shift_deg) {
    const eou::IntervalDirections iv = eou::interval_directions(log);
    ASSERT_EQ(iv.inc.size(), 8u);
    for (std::size_t k = 1; k < 8; ++k) {
        EXPECT_NEAR(iv.inc[k], std::asin(kDispIntervals[k].inc_sin), kTol) << "interval " << k;
        if (kDispIntervals[k].inc_sin == 0) {
            EXPECT_EQ(iv.azi[k], 0.0) << "vertical interval: azimuth 0 by convention";
            continue;
        }
        const double expect = std::fmod(kDispIntervals[k].azi_deg + azimuth_shift_deg, 360.0) * kDeg;
        EXPECT_NEAR(iv.azi[k], expect, 1e-12) << "interval " << k;
    }
}

TEST(InclinometerReader, DisplacementMillimetresAllQuadrants) {
    const InclinometerLog log = read_inclinometer_log_file(data("disp_hand.csv"));
    EXPECT_EQ(log.format, LogFormat::Displacement);
    EXPECT_EQ(log.hole, "D1");
    EXPECT_EQ(log.date, "2026-03-01");
    EXPECT_EQ(meta_value(log, "site"), "Test site Hamburg");
    EXPECT_EQ(meta_value(log, "probe_serial"), "P-1234");
    EXPECT_EQ(meta_value(log, "top_reference"), "casing top");
    expect_disp_intervals(log, 0.0);
    // Station 1 = mean of intervals 1 and 2: (0.01, 0.005) -> sin I = 0.0111803, azi 26.565 deg.
    EXPECT_NEAR(std::sin(log.survey.inc[1]), std::hypot(0.01, 0.005), kTol);
    EXPECT_NEAR(log.survey.azi[1], std::atan2(0.005, 0.01), kTol);
    EXPECT_NEAR(log.survey.md.back(), 3.5, kTol);
}

TEST(InclinometerReader, DisplacementCentimetresEqualMillimetres) {
    const InclinometerLog mm = read_inclinometer_log_file(data("disp_hand.csv"));
    const InclinometerLog cm = read_inclinometer_log_file(data("disp_hand_cm.csv"));
    expect_disp_intervals(cm, 0.0);
    const eou::LoggedDisplacement pm = eou::logged_displacement(mm), pc = eou::logged_displacement(cm);
    ASSERT_EQ(pc.north.size(), mm.survey.size());
    for (std::size_t k = 0; k < mm.survey.size(); ++k) {
        EXPECT_NEAR(cm.survey.inc[k], mm.survey.inc[k], kTol);
        EXPECT_NEAR(pc.north[k], pm.north[k], kTol);
    }
}

TEST(InclinometerReader, AAxisAzimuthRotatesEveryDirection) {
    LogReadOptions o;
    o.a_axis_azimuth = 90 * kDeg; // A+ points east, B+ south
    const InclinometerLog log = read_inclinometer_log_file(data("disp_hand.csv"), o);
    expect_disp_intervals(log, 90.0);
}

// Re-integration: the converted survey, desurveyed, returns the logged
// displacements. (a) Tangential sum of the interval tilts: exact at every depth. (b) eou's
// balanced tangential desurvey of the station directions: exact at the top and the toe, within
// L/4·|v_{k+1} - v_k| at interior depths (the bound stated in inclinometer.hpp). (c) Minimum
// curvature: within (b)'s bound plus the ratio-factor term, < 1e-6 m here (doglegs < 2 deg).
// Thesis Tables 4.1/4.2 would fail (a): they apply Eq. 4.1 to the cumulative values.
TEST(InclinometerReader, DisplacementReintegratesToLoggedValues) {
    for (const char* file : {"disp_hand.csv", "disp_hand_cm.csv"}) {
        const InclinometerLog log = read_inclinometer_log_file(data(file));
        const auto& s = log.survey;
        const eou::IntervalDirections iv = eou::interval_directions(log);
        const eou::LoggedDisplacement logged = eou::logged_displacement(log);
        ASSERT_EQ(logged.north.size(), s.size());
        double n = 0, e = 0;
        for (std::size_t k = 1; k < s.size(); ++k) {
            const double L = s.md[k] - s.md[k - 1];
            n += L * std::sin(iv.inc[k]) * std::cos(iv.azi[k]);
            e += L * std::sin(iv.inc[k]) * std::sin(iv.azi[k]);
            EXPECT_NEAR(n, logged.north[k], kTol) << file << " depth " << s.md[k];
            EXPECT_NEAR(e, logged.east[k], kTol) << file << " depth " << s.md[k];
        }
        for (auto method : {eou::PositionMethod::BalancedTangential, eou::PositionMethod::MinimumCurvature}) {
            const eou::Positions p = eou::compute_positions(s.md, s.inc, s.azi, method);
            const double extra = method == eou::PositionMethod::MinimumCurvature ? 1e-6 : 1e-12;
            for (std::size_t k = 0; k < s.size(); ++k) {
                double bound = extra;
                if (k > 0 && k + 1 < s.size()) {
                    const double L = s.md[k + 1] - s.md[k];
                    const double dv = std::hypot(
                        std::sin(iv.inc[k + 1]) * std::cos(iv.azi[k + 1]) -
                            std::sin(iv.inc[k]) * std::cos(iv.azi[k]),
                        std::sin(iv.inc[k + 1]) * std::sin(iv.azi[k + 1]) -
                            std::sin(iv.inc[k]) * std::sin(iv.azi[k]));
                    bound += L / 4 * dv;
                }
                const double err = std::hypot(p.north[k] - logged.north[k], p.east[k] - logged.east[k]);
                EXPECT_LE(err, bound) << file << " depth " << s.md[k];
            }
            EXPECT_NEAR(p.north.back(), logged.north.back(), extra) << "toe is exact";
            EXPECT_NEAR(p.east.back(), logged.east.back(), extra) << "toe is exact";
        }
    }
}

TEST(InclinometerReader, A0A180HandValues) {
    const InclinometerLog log = read_inclinometer_log_file(data("a0a180_hand.csv"));
    const eou::IntervalDirections iv = eou::interval_directions(log);
    EXPECT_EQ(log.format, LogFormat::A0A180);
    EXPECT_EQ(log.hole, "P7");
    // G = 25000: sin θ = (A0 - A180) / 2G.
    const double sin_expect[] = {420.0 / 50000, 0.04, 0.04, 0.04, 0.04, 0.0, std::hypot(0.02, 0.02)};
    const double azi_expect[] = {0, 0, 90, 180, 270, 0, 315};
    // 7 readings are 7 intervals of the wheel base (0.5 m, the spacing), hanging below the
    // reading depths (top wheels): 8 stations 0.5 .. 4.0 m; interval k + 1 is reading k.
    ASSERT_EQ(log.survey.size(), 8u);
    EXPECT_DOUBLE_EQ(log.survey.md.front(), 0.5);
    EXPECT_DOUBLE_EQ(log.survey.md.back(), 4.0);
    for (std::size_t k = 0; k < 7; ++k) {
        EXPECT_NEAR(std::sin(iv.inc[k + 1]), sin_expect[k], kTol) << "reading " << k;
        if (sin_expect[k] > 0) {
            EXPECT_NEAR(iv.azi[k + 1], azi_expect[k] * kDeg, 1e-12) << "reading " << k;
        }
    }
    // Every checksum is 20: mean 20, σ 0, nothing flagged.
    EXPECT_DOUBLE_EQ(log.checksum_a.mean, 20.0);
    EXPECT_DOUBLE_EQ(log.checksum_b.mean, 20.0);
    EXPECT_DOUBLE_EQ(log.checksum_a.sigma, 0.0);
    EXPECT_EQ(log.flagged, 0u);
}

TEST(InclinometerReader, A0A180DegreesAndBottomUpOrder) {
    std::istringstream in("# hole: X\ndepth,A0,A180,B0,B180\n1.0,0,0,0,0\n0.5,1.5,-0.5,0,0\n");
    LogReadOptions o;
    o.probe_units = eou::io::ProbeUnits::Degrees;
    const InclinometerLog log = read_inclinometer_log(in, "x.csv", o);
    const eou::IntervalDirections iv = eou::interval_directions(log);
    ASSERT_EQ(log.survey.size(), 3u) << "2 readings, 2 intervals";
    EXPECT_DOUBLE_EQ(log.survey.md[0], 0.5) << "sorted top-down";
    EXPECT_DOUBLE_EQ(log.survey.md[2], 1.5);
    EXPECT_NEAR(iv.inc[1], 1.0 * kDeg, kTol) << "(1.5 - -0.5)/2 = 1 deg";
    EXPECT_EQ(log.survey.line[0], 4);
}

// Checksum statistics: 40 readings with checksums 18, 22, 18, ... (mean 20), then reading 10
// (an 18) replaced by 60. Mean = 20 + 42/40 = 21.05; σ from the 40 values (n-1); only
// reading 10 lies beyond 3σ. Flagged, not dropped.
TEST(InclinometerReader, ChecksumStatisticsAndFlaggedOutlier) {
    std::ostringstream s;
    s << "# hole: C\ndepth,A0,A180,B0,B180\n";
    std::vector<double> c;
    for (int k = 0; k < 40; ++k) {
        double ck = k % 2 ? 22 : 18;
        if (k == 10) ck = 60;
        c.push_back(ck);
        s << 0.5 * (k + 1) << ',' << 500 + ck / 2 << ',' << -500 + ck / 2 << ",5,5\n";
    }
    std::istringstream in(s.str());
    const InclinometerLog log = read_inclinometer_log(in, "c.csv");
    const eou::IntervalDirections iv = eou::interval_directions(log);
    EXPECT_NEAR(log.checksum_a.mean, 21.05, 1e-12);
    double ss = 0;
    for (double x : c) ss += (x - 21.05) * (x - 21.05);
    EXPECT_NEAR(log.checksum_a.sigma, std::sqrt(ss / 39), 1e-12);
    EXPECT_EQ(log.flagged, 1u);
    EXPECT_EQ(log.flags[11], eou::ReadingFlag::ChecksumA) << "the station at the foot of reading 10's interval";
    EXPECT_EQ(log.survey.size(), 41u) << "flagged readings are kept (40 intervals)";
    EXPECT_NEAR(std::sin(iv.inc[11]), 0.02, kTol) << "the checksum does not enter the tilt";
    EXPECT_EQ(log.warnings.size(), 1u);
    EXPECT_NE(log.warnings[0].find("c.csv:13"), std::string::npos) << log.warnings[0];
}

// Every checksum is exactly -7 in the file (A0 = a - 6, A180 = -a - 1, two decimals), but the
// sums of the two doubles differ from -7 by a few ulps. That is rounding of the decimal
// readings, not a spread of the probe: σ is 0 and nothing is flagged. (Flagging at 3·σ of the
// rounding noise marked about half such a log.) With one reading off by 0.01 the σ is real
// and only that reading lies beyond 3σ.
TEST(InclinometerReader, ChecksumRoundingIsNotSpread) {
    auto log_text = [](int outlier) {
        std::string s = "# hole: R\ndepth,A0,A180,B0,B180\n";
        char row[96];
        for (int k = 1; k <= 400; ++k) {
            const double a = 80 * std::sin(0.01 * k), b = 40 * std::cos(0.013 * k);
            std::snprintf(row, sizeof row, "%.1f,%.2f,%.2f,%.2f,%.2f\n", 0.5 * k, a - 6,
                          -a - 1 + (k == outlier ? 0.01 : 0.0), b + 3, -b + 2);
            s += row;
        }
        return s;
    };
    std::istringstream in(log_text(0));
    const InclinometerLog log = read_inclinometer_log(in, "r.csv");
    EXPECT_NEAR(log.checksum_a.mean, -7.0, 1e-12);
    EXPECT_NEAR(log.checksum_b.mean, 5.0, 1e-12);
    EXPECT_EQ(log.checksum_a.sigma, 0.0);
    EXPECT_EQ(log.checksum_b.sigma, 0.0);
    EXPECT_EQ(log.flagged, 0u);
    EXPECT_TRUE(log.warnings.empty()) << log.warnings.front();

    std::istringstream in2(log_text(100));
    const InclinometerLog one = read_inclinometer_log(in2, "r.csv");
    EXPECT_GT(one.checksum_a.sigma, 0.0);
    EXPECT_EQ(one.checksum_b.sigma, 0.0);
    EXPECT_EQ(one.flagged, 1u);
    EXPECT_EQ(one.flags[100], eou::ReadingFlag::ChecksumA) << "the foot of reading 100's interval";
}

// The same hole as N = 50 A0/A180 readings (0.5 .. 25 m, wheel base 0.5 m, depth at the top
// wheels) and as the cumulative displacement at the 51 depths 0.5 .. 25.5 m that those
// intervals give (A: L (A0 - A180) / 2G summed, in mm; G = 25000, L = 0.5 m: ta = 0.02 mm).
// Both give the same survey: 51 stations, depth 25 m, the same toe. With the depth at the bottom
// wheels the same readings cover 0 .. 25 m.
TEST(InclinometerReader, A0A180AndDisplacementOfTheSameHoleAgree) {
    std::ostringstream a, d;
    a << "# hole: H\ndepth,A0,A180,B0,B180\n";
    d << "# hole: H\ndepth,A_mm,B_mm\n0.5,0,0\n";
    long ca = 0, cb = 0; // cumulative, units of 0.02 mm
    for (int k = 1; k <= 50; ++k) {
        const int ta = 100 + 7 * (k % 5), tb = -40 + 3 * (k % 7); // A0 - A180 = 2 ta etc.
        a << 0.5 * k << ',' << 10 + ta << ',' << 10 - ta << ',' << 5 + tb << ',' << 5 - tb << '\n';
        ca += ta;
        cb += tb;
        d << 0.5 * (k + 1) << ',' << ca / 50.0 << ',' << cb / 50.0 << '\n';
    }
    std::istringstream ia(a.str()), id(d.str());
    const InclinometerLog la = read_inclinometer_log(ia, "a.csv"), ld = read_inclinometer_log(id, "d.csv");
    ASSERT_EQ(la.survey.size(), 51u);
    ASSERT_EQ(ld.survey.size(), 51u);
    const eou::LoggedDisplacement pa = eou::logged_displacement(la), pd = eou::logged_displacement(ld);
    EXPECT_DOUBLE_EQ(la.survey.md.back() - la.survey.md.front(), 25.0);
    for (std::size_t k = 0; k < 51; ++k) {
        EXPECT_DOUBLE_EQ(la.survey.md[k], ld.survey.md[k]) << k;
        EXPECT_NEAR(la.survey.inc[k], ld.survey.inc[k], 1e-15) << k;
        EXPECT_NEAR(la.survey.azi[k], ld.survey.azi[k], 1e-12) << k;
        EXPECT_NEAR(pa.north[k], pd.north[k], 1e-15) << k;
        EXPECT_NEAR(pa.east[k], pd.east[k], 1e-15) << k;
    }
    LogReadOptions bottom;
    bottom.reading_depth = eou::io::ReadingDepth::BottomWheel;
    std::istringstream ib(a.str());
    const InclinometerLog lb = read_inclinometer_log(ib, "a.csv", bottom);
    EXPECT_DOUBLE_EQ(lb.survey.md.front(), 0.0);
    EXPECT_DOUBLE_EQ(lb.survey.md.back(), 25.0);
    for (std::size_t k = 0; k < 51; ++k) EXPECT_EQ(lb.survey.inc[k], la.survey.inc[k]) << k;
}

// A missing reading leaves a gap, bridged along the tilt above (warned, flagged "gap");
// readings closer than the wheel base would overlap (error naming the line).
TEST(InclinometerReader, A0A180GapAndOverlap) {
    std::istringstream gap("depth,A0,A180,B0,B180\n0.5,100,-100,0,0\n1.0,100,-100,0,0\n2.0,100,-100,0,0\n");
    const InclinometerLog g = read_inclinometer_log(gap, "g.csv");
    ASSERT_EQ(g.survey.size(), 5u);
    EXPECT_DOUBLE_EQ(g.survey.md.back(), 2.5);
    EXPECT_EQ(g.flags[3], eou::ReadingFlag::Gap);
    EXPECT_STREQ(eou::reading_flag_name(g.flags[3]), "gap");
    ASSERT_EQ(g.warnings.size(), 1u);
    EXPECT_NE(g.warnings[0].find("g.csv:4: 0.5 m between"), std::string::npos) << g.warnings[0];
    LogReadOptions o;
    o.wheel_base = 0.6;
    std::istringstream over("depth,A0,A180,B0,B180\n0.5,100,-100,0,0\n1.0,100,-100,0,0\n");
    const auto e = input_errors([&] { read_inclinometer_log(over, "o.csv", o); });
    ASSERT_EQ(e.size(), 1u) << "overlap accepted";
    EXPECT_TRUE(has(e[0], "o.csv:3")) << e[0].what();
    EXPECT_TRUE(has(e[0], "less than the wheel base 0.6 m")) << e[0].what();
}

TEST(InclinometerReader, SurveyFormatDelegatesToSurveyCsv) {
    std::istringstream in("# hole: S1\nmd,inc,azi\n0,0,0\n10,1,45\n");
    const InclinometerLog log = read_inclinometer_log(in, "s.csv");
    EXPECT_EQ(log.format, LogFormat::Survey);
    EXPECT_EQ(log.hole, "S1");
    EXPECT_NEAR(log.survey.inc[1], 1 * kDeg, kTol);
}

// The reader asks a seekable stream for its size (to size its arrays) and must leave a
// stream that cannot tell, or one already partly read, as it found it: the same log from a
// string stream, from a stream that cannot seek, and from a stream whose first line was read
// by the caller.
TEST(InclinometerReader, SeekableAndUnseekableStreamsReadTheSame) {
    const std::string text = "# hole: P1\ndepth,A0,A180,B0,B180\n0.5,420,-420,10,-10\n"
                             "1.0,1010,-990,30,-10\n1.5,1010,-990,1010,-990\n";
    struct NoSeek : std::streambuf {
        explicit NoSeek(const std::string& s) {
            char* p = const_cast<char*>(s.data());
            setg(p, p, p + s.size());
        }
    };
    std::istringstream seekable(text);
    const InclinometerLog a = read_inclinometer_log(seekable, "p.csv");
    NoSeek buf(text);
    std::istream unseekable(&buf);
    const InclinometerLog b = read_inclinometer_log(unseekable, "p.csv");
    std::istringstream later("preamble the caller reads\n" + text);
    std::string first;
    std::getline(later, first);
    const InclinometerLog c = read_inclinometer_log(later, "p.csv");
    ASSERT_EQ(a.survey.size(), 4u);
    for (const InclinometerLog* l : {&b, &c}) {
        EXPECT_EQ(l->hole, "P1");
        EXPECT_EQ(l->survey.md, a.survey.md);
        EXPECT_EQ(l->survey.inc, a.survey.inc);
        EXPECT_EQ(l->survey.azi, a.survey.azi);
        EXPECT_EQ(l->survey.line, a.survey.line);
    }
}

// A repeated depth is an error, and so is the interval of zero length it makes (a displacement
// change over 0 m; its direction is NaN along one axis and infinite along the other).
TEST(InclinometerReader, ZeroLengthIntervalIsAnErrorToo) {
    std::istringstream in("depth_m,A_mm,B_mm\n0,0,0\n1,0,0\n1,0,5\n");
    const auto e = input_errors([&] { read_inclinometer_log(in, "z.csv"); });
    ASSERT_EQ(e.size(), 2u);
    EXPECT_TRUE(has(e[0], "repeats line 3")) << e[0].what();
    EXPECT_TRUE(has(e[1], "exceeds the interval length 0 m")) << e[1].what();
}

// A read error is reported as one, not as a short or empty log (a directory opens but cannot be
// read).
TEST(InclinometerReader, ReadErrorIsReported) {
    const auto dir = input_errors([] { read_inclinometer_log_file(eou::test::source_path("tests/data/batch")); });
    ASSERT_EQ(dir.size(), 1u);
    EXPECT_TRUE(has(dir[0], "read error")) << dir[0].what();
    const auto none = input_errors(
        [] { read_inclinometer_log_file(eou::test::source_path("tests/data/batch/no-such-log.csv")); });
    ASSERT_EQ(none.size(), 1u);
    EXPECT_TRUE(has(none[0], "no-such-log.csv: cannot open the file for reading")) << none[0].what();
}

// Rows are read in place when their numbers are plain and by the general field splitter
// otherwise; both read the same values (the plain log against logs whose rows take either path). Tab-delimited: blanks around a number are allowed, but
// a tab is the delimiter, so an empty field is an error at its column, not the next field's
// value (a row one field short would otherwise read shifted). Extra fields after the last
// column read are ignored.
TEST(InclinometerReader, PlainAndGeneralRowsReadTheSame) {
    const std::string plain = "depth,A0,A180,B0,B180\n0.5,12.5,-10.5,3,-1\n1.0,20,-18,4,-2\n";
    const std::string mixed = "depth\tA0\tA180\tB0\tB180\tnote\n"
                              "0.5\t 12.5 \t-10.5\t3\t-1\t\"a, b\"\n"
                              "\"1.0\"\t20\t-18\t4\t-2\n";
    std::istringstream a(plain), b(mixed);
    const InclinometerLog la = read_inclinometer_log(a, "a.csv");
    const auto quoted = input_errors([&] { read_inclinometer_log(b, "b.csv"); });
    ASSERT_EQ(quoted.size(), 1u) << "a quoted depth is not a number";
    EXPECT_EQ(quoted[0].where().line, 3);
    EXPECT_EQ(quoted[0].where().column, 1);
    const auto same = [&la](const std::string& text) {
        std::istringstream in(text);
        const InclinometerLog l = read_inclinometer_log(in, "c.csv");
        ASSERT_EQ(la.survey.size(), l.survey.size()) << text;
        for (std::size_t k = 0; k < la.survey.size(); ++k) {
            EXPECT_EQ(la.survey.md[k], l.survey.md[k]) << text;
            EXPECT_EQ(la.survey.inc[k], l.survey.inc[k]) << text;
            EXPECT_EQ(la.survey.azi[k], l.survey.azi[k]) << text;
        }
    };
    // blanks around numbers, a quoted field after the last column read (in place)
    same("depth\tA0\tA180\tB0\tB180\tnote\n0.5\t 12.5 \t-10.5\t3\t-1\t\"a, b\"\n"
         "1.0 \t20\t-18\t4\t-2\n");
    // a quoted field before the columns read, and a leading vertical tab (the general path)
    same("depth,note,A0,A180,B0,B180\n0.5,\"a, b\",12.5,-10.5,3,-1\n1.0,x,\v20,-18,4,-2\n");
    // tab-delimited, the first column empty and not read: the leading tab is its delimiter
    same("note\tdepth\tA0\tA180\tB0\tB180\n\t0.5\t12.5\t-10.5\t3\t-1\nx\t1.0\t20\t-18\t4\t-2\n");
    std::istringstream empty("depth\tA0\tA180\tB0\tB180\tnote\n0.5\t12\t\t3\t-1\t7\n");
    const auto e = input_errors([&] { read_inclinometer_log(empty, "e.csv"); });
    ASSERT_EQ(e.size(), 1u) << "an empty A180 field";
    EXPECT_EQ(e[0].where().line, 2);
    EXPECT_EQ(e[0].where().column, 8) << e[0].what();
    EXPECT_TRUE(has(e[0], "'A180'")) << e[0].what();
}

// An interval's displacement may not exceed its length, nor a reading's tilt 90 degrees: the
// limit is |v| = 1, whichever side of it the numbers fall on by a hair.
TEST(InclinometerReader, TiltLimitIsOneExactly) {
    for (const auto& [mm, ok] : {std::pair{499.9, true}, {499.9999, true}, {499.99999, true}, {500.00001, false}}) {
        char text[128];
        std::snprintf(text, sizeof text, "depth_m,A_mm,B_mm\n0,0,0\n0.5,%.9f,%.9f\n", 0.6 * mm, 0.8 * mm);
        std::istringstream in(text);
        if (ok) {
            EXPECT_NO_THROW(read_inclinometer_log(in, "d.csv")) << text;
        } else {
            EXPECT_THROW(read_inclinometer_log(in, "d.csv"), eou::InputError) << text;
        }
    }
    // a0a180, G = 25000: sin = (A0 - A180) / 2G along A and B.
    for (const auto& [units, ok] : {std::pair{24999.9, true}, {24999.99, true}, {25000.01, false}}) {
        char text[160];
        std::snprintf(text, sizeof text, "depth,A0,A180,B0,B180\n0.5,%.4f,%.4f,%.4f,%.4f\n1,0,0,0,0\n",
                      0.6 * units, -0.6 * units, 0.8 * units, -0.8 * units);
        std::istringstream in(text);
        if (ok) {
            EXPECT_NO_THROW(read_inclinometer_log(in, "a.csv")) << text;
        } else {
            EXPECT_THROW(read_inclinometer_log(in, "a.csv"), eou::InputError) << text;
        }
    }
}

TEST(InclinometerReader, ErrorsCarryFileAndLine) {
    std::istringstream bad("depth_m,A_mm,B_mm\n0,0,0\n0.5,1..2,0\n1.0,0,x\n");
    const auto e = input_errors([&] { read_inclinometer_log(bad, "bad.csv"); });
    ASSERT_EQ(e.size(), 2u);
    EXPECT_EQ(e[0].where().line, 3);
    EXPECT_EQ(e[0].where().column, 5);
    EXPECT_EQ(e[1].where().line, 4);
    std::istringstream unknown("foo,bar\n1,2\n");
    EXPECT_THROW(read_inclinometer_log(unknown, "u.csv"), eou::InputError);
    std::istringstream toolarge("depth_m,A_mm,B_mm\n0,0,0\n0.5,600,0\n");
    EXPECT_THROW(read_inclinometer_log(toolarge, "t.csv"), eou::InputError);
}

// The two steps of read_inclinometer_log, read_log_readings (the rows as written, in file order)
// and desurvey_log, give the same log as the one call, for each format, when the log reads:
// the hand logs, and a0a180.csv below with a gap, a checksum outlier and bottom-up rows.
TEST(InclinometerReader, ReadingsThenDesurveyIsTheWholeRead) {
    std::string text = "# hole: G\n# date: 2026-05-01\n# latitude_deg: 52\ndepth,A0,A180,B0,B180\n";
    for (int k = 30; k >= 1; --k)
        if (k != 12) text += std::to_string(0.5 * k) + "," + std::to_string(100 + k) + "," +
                             std::to_string(-90 - k + (k == 20 ? 50 : k % 3)) + ",5,-1\n";
    const std::string path = eou::test::temp_dir() + "/g.csv";
    eou::test::write_file(path, text);
    for (const std::string& file : {data("a0a180_hand.csv"), data("disp_hand.csv"), data("disp_hand_cm.csv"), path}) {
        const InclinometerLog whole = read_inclinometer_log_file(file);
        eou::io::LogReadings r = eou::io::read_log_readings_file(file);
        EXPECT_EQ(r.format, whole.format) << file;
        EXPECT_TRUE(r.survey.md.empty()) << file << ": no stations before the desurvey";
        const InclinometerLog two = eou::io::desurvey_log(std::move(r), LogReadOptions{});
        EXPECT_EQ(two.hole, whole.hole) << file;
        EXPECT_EQ(two.survey.source, whole.survey.source) << file;
        EXPECT_EQ(two.survey.metadata, whole.survey.metadata) << file;
        EXPECT_EQ(two.survey.md, whole.survey.md) << file;
        EXPECT_EQ(two.survey.inc, whole.survey.inc) << file;
        EXPECT_EQ(two.survey.azi, whole.survey.azi) << file;
        EXPECT_EQ(two.survey.line, whole.survey.line) << file;
        EXPECT_EQ(two.disp_a, whole.disp_a) << file;
        EXPECT_EQ(two.flags, whole.flags) << file;
        EXPECT_EQ(two.flags.size(), whole.survey.size()) << file;
        EXPECT_EQ(two.date, whole.date) << file;
        EXPECT_EQ(two.survey.params.latitude, whole.survey.params.latitude) << file;
        EXPECT_EQ(two.warnings, whole.warnings) << file;
        EXPECT_EQ(two.flagged, whole.flagged) << file;
        EXPECT_EQ(two.checksum_a.mean, whole.checksum_a.mean) << file;
        EXPECT_EQ(two.checksum_a.sigma, whole.checksum_a.sigma) << file;
        EXPECT_EQ(two.checksum_b.count, whole.checksum_b.count) << file;
    }
    const InclinometerLog g = read_inclinometer_log_file(path);
    EXPECT_EQ(g.flagged, 1u) << "reading 20's checksum";
    EXPECT_EQ(g.warnings.size(), 2u) << "the checksum and the gap";
    EXPECT_TRUE(g.survey.params.latitude.has_value());
    std::remove(path.c_str());
    // The rows of a0a180_hand.csv as written: 7 readings from line 6.
    const eou::io::LogReadings r = eou::io::read_log_readings_file(data("a0a180_hand.csv"));
    ASSERT_EQ(r.probe.depth.size(), 7u);
    EXPECT_EQ(r.probe.line.front(), 6);
    EXPECT_EQ(r.probe.depth[1], 1.0);
    EXPECT_EQ(r.probe.a0[1], 1010.0);
    EXPECT_EQ(r.probe.a180[1], -990.0);
    EXPECT_EQ(r.probe.b0[2], 1010.0);
    EXPECT_EQ(r.probe.b180[6], 510.0);
    EXPECT_EQ(r.hole, "P7");
}

// The reader sizes its arrays from the input's size and the mean length of the first rows;
// the estimate is only a capacity. Rows much longer, then much shorter, than the first ones
// (an unused note column), and the reverse, read the same from a stream that can tell its size
// and from one that cannot; the values are those written.
TEST(InclinometerReader, RowArraysDoNotDependOnTheSizeEstimate) {
    struct NoSeek : std::streambuf {
        explicit NoSeek(const std::string& s) {
            char* p = const_cast<char*>(s.data());
            setg(p, p, p + s.size());
        }
    };
    for (const bool long_first : {true, false}) {
        std::ostringstream o;
        o << "depth,A0,A180,B0,B180,note\n";
        const std::string note(200, 'x');
        const int n = 30000;
        for (int k = 1; k <= n; ++k)
            o << 0.5 * k << ',' << k % 97 << ',' << -(k % 89) << ',' << k % 13 << ",-3,"
              << ((k <= 5000) == long_first ? note : "") << '\n';
        const std::string text = o.str();
        std::istringstream seekable(text);
        const eou::io::LogReadings a = eou::io::read_log_readings(seekable, "n.csv");
        NoSeek buf(text);
        std::istream unseekable(&buf);
        const eou::io::LogReadings b = eou::io::read_log_readings(unseekable, "n.csv");
        ASSERT_EQ(a.probe.depth.size(), static_cast<std::size_t>(n));
        for (int k = 1; k <= n; k += 997) {
            const auto i = static_cast<std::size_t>(k - 1);
            EXPECT_EQ(a.probe.depth[i], 0.5 * k);
            EXPECT_EQ(a.probe.a0[i], k % 97);
            EXPECT_EQ(a.probe.a180[i], -(k % 89));
            EXPECT_EQ(a.probe.b0[i], k % 13);
            EXPECT_EQ(a.probe.b180[i], -3.0);
            EXPECT_EQ(a.probe.line[i], k + 1);
        }
        for (const eou::io::LogReadings* r : {&b}) {
            EXPECT_EQ(r->probe.depth, a.probe.depth);
            EXPECT_EQ(r->probe.a0, a.probe.a0);
            EXPECT_EQ(r->probe.a180, a.probe.a180);
            EXPECT_EQ(r->probe.b0, a.probe.b0);
            EXPECT_EQ(r->probe.b180, a.probe.b180);
            EXPECT_EQ(r->probe.line, a.probe.line);
        }
    }
}

// The mathematics without a file: N readings of the same tilt, sinθ = 0.02 along A (A0 - A180
// = 2G·0.02 = 1000 with G = 25000) and 0.01 along B, wheel base 0.5 m from the spacing. Every
// interval and station has sin I = |(0.02, 0.01)|, the azimuth atan2(0.01, 0.02) with the A axis
// north, and the profile grows by L·(0.02, 0.01) per reading from 0 at the top of the first.
TEST(InclinometerDesurvey, ConstantTiltClosedForm) {
    eou::ProbeReadings r;
    r.source = "in-memory";
    const std::size_t n = 6;
    for (std::size_t k = 0; k < n; ++k) {
        r.depth.push_back(1.0 + 0.5 * static_cast<double>(k));
        r.a0.push_back(520), r.a180.push_back(-480); // checksum 40
        r.b0.push_back(255), r.b180.push_back(-245); // checksum 10
        r.line.push_back(static_cast<int>(k) + 2);
    }
    const InclinometerLog log = eou::desurvey_a0a180(std::move(r), eou::ProbeOptions{});
    ASSERT_EQ(log.survey.size(), n + 1);
    const double sin_i = std::hypot(0.02, 0.01), azi = std::atan2(0.01, 0.02);
    for (std::size_t k = 0; k <= n; ++k) {
        EXPECT_NEAR(log.survey.md[k], 1.0 + 0.5 * static_cast<double>(k), 1e-15) << k;
        EXPECT_NEAR(std::sin(log.survey.inc[k]), sin_i, 1e-15) << k;
        EXPECT_NEAR(log.survey.azi[k], azi, 1e-15) << k;
        EXPECT_NEAR(log.disp_a[k], 0.5 * 0.02 * static_cast<double>(k), 1e-15) << k;
        EXPECT_NEAR(log.disp_b[k], 0.5 * 0.01 * static_cast<double>(k), 1e-15) << k;
        EXPECT_EQ(log.flags[k], eou::ReadingFlag::None) << k;
    }
    EXPECT_EQ(log.survey.line.front(), 2);
    EXPECT_EQ(log.survey.line.back(), static_cast<int>(n) + 1);
    EXPECT_DOUBLE_EQ(log.checksum_a.mean, 40.0);
    EXPECT_DOUBLE_EQ(log.checksum_b.mean, 10.0);
    const eou::IntervalDirections iv = eou::interval_directions(log);
    for (std::size_t k = 1; k <= n; ++k) EXPECT_NEAR(std::sin(iv.inc[k]), sin_i, 1e-15) << k;
    // A axis east: everything turns by 90 degrees.
    eou::ProbeOptions east;
    east.a_axis_azimuth = 90 * kDeg;
    eou::ProbeReadings r2;
    r2.source = "in-memory";
    r2.depth = {1.0, 1.5};
    r2.a0 = {520, 520}, r2.a180 = {-480, -480}, r2.b0 = {255, 255}, r2.b180 = {-245, -245};
    r2.line = {2, 3};
    const InclinometerLog turned = eou::desurvey_a0a180(std::move(r2), east);
    EXPECT_NEAR(turned.survey.azi[1], azi + 90 * kDeg, 1e-15);
    const eou::LoggedDisplacement ne = eou::logged_displacement(turned);
    EXPECT_NEAR(ne.north[2], -2 * 0.5 * 0.01, 1e-15) << "B points south";
    EXPECT_NEAR(ne.east[2], 2 * 0.5 * 0.02, 1e-15);
}

// Errors found before the desurvey (rows the reader could not read) are reported with the
// desurvey's own, in that order.
TEST(InclinometerDesurvey, EarlierErrorsAreReportedWithItsOwn) {
    eou::ProbeReadings r;
    r.source = "e.csv";
    r.depth = {0.5, 1.0};
    r.a0 = {60000, 10}, r.a180 = {-60000, 10}, r.b0 = {0, 0}, r.b180 = {0, 0}; // sinθ = 2.4
    r.line = {2, 4};
    std::vector<eou::InputError> before{eou::InputError({"e.csv", 3, 5, "A0"}, "cannot parse")};
    const auto e = input_errors([&] { eou::desurvey_a0a180(std::move(r), eou::ProbeOptions{}, before); });
    ASSERT_EQ(e.size(), 2u) << "a tilt beyond 1 accepted";
    EXPECT_EQ(e[0].where().line, 3);
    EXPECT_EQ(e[1].where().line, 2);
    EXPECT_TRUE(has(e[1], "sin(tilt) = 2.4")) << e[1].what();
}

// Every checksum warning comes before every gap warning (the order of the two checks), even when
// the gap is higher up the log; each names its line.
TEST(InclinometerReader, ChecksumWarningsComeBeforeGapWarnings) {
    std::ostringstream t;
    t << "depth,A0,A180,B0,B180\n"; // line 1; reading k (depth 0.5 k) on line k + 1 up to k = 3
    for (int k = 1; k <= 40; ++k) {
        if (k == 4) continue;                           // reading 5 (line 5) follows a gap
        const int c = k == 21 ? 80 : (k % 2 ? 18 : 22); // reading 21 (line 21): an outlier
        t << 0.5 * k << ',' << 500 + c / 2 << ',' << -500 + c / 2 << ",5,5\n";
    }
    std::istringstream in(t.str());
    const InclinometerLog log = read_inclinometer_log(in, "w.csv");
    ASSERT_EQ(log.warnings.size(), 2u);
    EXPECT_NE(log.warnings[0].find("w.csv:21: checksum A0+A180 = 80"), std::string::npos) << log.warnings[0];
    EXPECT_NE(log.warnings[1].find("w.csv:5: 0.5 m between"), std::string::npos) << log.warnings[1];
}

// A row that does not parse, a repeated depth and a tilt beyond 1 in one log: one InputErrors
// with all three, in that order (the reader's, then the depths', then the readings').
TEST(InclinometerReader, RowDepthAndTiltErrorsComeTogether) {
    std::istringstream in("depth,A0,A180,B0,B180\n"
                          "0.5,10,10,0,0\n"
                          "1.0,x,10,0,0\n"
                          "1.5,10,10,0,0\n"
                          "1.5,10,10,0,0\n"
                          "2.0,40000,-40000,0,0\n");
    const auto e = input_errors([&] { read_inclinometer_log(in, "t.csv"); });
    ASSERT_EQ(e.size(), 3u);
    EXPECT_EQ(e[0].where().line, 3);
    EXPECT_TRUE(has(e[0], "cannot parse \"x\"")) << e[0].what();
    EXPECT_EQ(e[1].where().line, 5);
    EXPECT_TRUE(has(e[1], "repeats line 4")) << e[1].what();
    EXPECT_EQ(e[2].where().line, 6);
    EXPECT_TRUE(has(e[2], "sin(tilt) = 1.6 > 1")) << e[2].what();
}

// The arrays are sized from the input's size when it can tell (a file, a string stream): within
// a few per cent of the rows, where doubling from 4096 would give 32768 for 20,000 rows. A log
// that is mostly one long comment after its rows keeps no more than a quarter more than its rows.
TEST(InclinometerReader, RowArraysAreSizedFromTheInput) {
    std::ostringstream o;
    o << "depth,A_mm,B_mm\n";
    const std::size_t n = 20000;
    for (std::size_t k = 1; k <= n; ++k) o << 10000 + k << ",1.5,-2.5\n"; // rows of one length
    const std::string text = o.str();
    std::istringstream sized(text);
    const eou::io::LogReadings a = eou::io::read_log_readings(sized, "s.csv");
    ASSERT_EQ(a.displacement.depth.size(), n);
    EXPECT_LE(a.displacement.depth.capacity(), n + n / 20 + 64);
    EXPECT_LE(a.displacement.line.capacity(), n + n / 20 + 64);
    std::istringstream tail(text + "# " + std::string(4'000'000, 'c') + "\n");
    const InclinometerLog log = read_inclinometer_log(tail, "c.csv");
    ASSERT_EQ(log.survey.size(), n);
    for (const std::vector<double>* v : {&log.survey.md, &log.disp_a, &log.disp_b})
        EXPECT_LE(v->capacity(), n + n / 4 + 64);
    EXPECT_LE(log.survey.line.capacity(), n + n / 4 + 64);
}

// Readings built in memory are checked as the reader checks a file: columns of one length
// (else Error) and finite values (else InputError at the row's line); and the probe options
// (else Error).
TEST(InclinometerDesurvey, ReadingsAreChecked) {
    eou::ProbeReadings r;
    r.source = "m";
    r.depth = {0.5, 1.0};
    r.a0 = {1, 2}, r.a180 = {1, 2}, r.b0 = {1, 2}, r.b180 = {1};
    r.line = {2, 3};
    EXPECT_THROW(eou::desurvey_a0a180(eou::ProbeReadings(r), eou::ProbeOptions{}), eou::Error);
    r.b180 = {1, 2};
    for (const double bad : {HUGE_VAL, std::nan(""), 0.0}) { // every tilt 0, or no tilt at all
        eou::ProbeOptions o;
        o.probe_constant = bad;
        EXPECT_THROW(eou::desurvey_a0a180(eou::ProbeReadings(r), o), eou::Error) << bad;
    }
    eou::ProbeOptions turned;
    turned.a_axis_azimuth = std::nan("");
    EXPECT_THROW(eou::desurvey_a0a180(eou::ProbeReadings(r), turned), eou::Error);
    r.depth[1] = std::nan("");
    const auto nan = input_errors([&] { eou::desurvey_a0a180(eou::ProbeReadings(r), eou::ProbeOptions{}); });
    ASSERT_EQ(nan.size(), 1u) << "NaN depth accepted";
    EXPECT_EQ(nan[0].where().line, 3);
    EXPECT_TRUE(has(nan[0], "depth is not a finite number")) << nan[0].what();
    eou::DisplacementReadings d;
    d.source = "d";
    d.depth = {0.5, 1.0};
    d.a = {0, HUGE_VAL}, d.b = {0, 0};
    d.line = {2, 3};
    const auto inf = input_errors([&] { eou::desurvey_displacement(std::move(d), 0.0); });
    ASSERT_EQ(inf.size(), 1u) << "infinite displacement accepted";
    EXPECT_EQ(inf[0].where().line, 3);
    EXPECT_TRUE(has(inf[0], "column 'A' is not a finite number")) << inf[0].what();
}

} // namespace
