// Numeric options and input values outside the range their computation supports: refused with
// exit 2 and a message naming the option (or file and field) and the accepted range, never a
// NaN/Inf in the output and never an unbounded computation (README "Reliability").
#include "test_util.hpp"

#include "cli/option_range.hpp"
#include "eou/error.hpp"
#include "eou/io/table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

using eou::test::run_cli;
using eou::test::source_path;

TEST(OptionRange, RealValidatorAcceptsInsideAndNamesTheRangeOutside) {
    const eou::cli::RealRange r{1e-6, 1e9, "Hz"};
    EXPECT_EQ(eou::cli::range_problem(1.0, r), "");
    EXPECT_EQ(eou::cli::range_problem(1e9, r), "");
    EXPECT_EQ(eou::cli::range_problem(1e-300, r),
              "1e-300 Hz is outside the accepted range [1e-06, 1000000000] Hz");
    for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity(), -1e308, 2e9})
        EXPECT_NE(eou::cli::range_problem(bad, r), "") << bad;
    const eou::cli::RealRange open{0, 100, "", true};
    EXPECT_NE(eou::cli::range_problem(0.0, open), "");
    EXPECT_EQ(eou::cli::range_problem(100.0, open), "");
    EXPECT_EQ(eou::cli::range_text(open), "(0, 100]");
    try {
        eou::cli::check_range("--k", 1e308, open);
        FAIL() << "accepted";
    } catch (const eou::InputError &e) {
        EXPECT_EQ(std::string(e.what()), "--k: 1e+308 is outside the accepted range (0, 100]");
    }
}

TEST(OptionRange, IntegerValidatorsRefuseWrapAroundAndSaturation) {
    auto u = eou::cli::unsigned_in(0, std::numeric_limits<std::uint64_t>::max());
    for (std::string ok : {"0", "1", "18446744073709551615"})
        EXPECT_EQ(u(ok), "") << ok;
    for (std::string bad :
         {"-1", "-2", "18446744073709551616", "99999999999999999999999", "1e3", "0x10", "", " 1"})
        EXPECT_NE(u(bad), "") << bad;
    auto i = eou::cli::integer_in(-5, 5);
    for (std::string ok : {"-5", "0", "+5"})
        EXPECT_EQ(i(ok), "") << ok;
    for (std::string bad : {"-6", "6", "9223372036854775808", "1.5"})
        EXPECT_NE(i(bad), "") << bad;
    // Text that is not a number at all is left to CLI11's "Could not convert" for reals.
    auto r = eou::cli::real_in({0, 1});
    std::string word = "abc";
    EXPECT_EQ(r(word), "");
}

TEST(OptionRange, TableWriterNeverWritesANonFiniteNumber) {
    eou::io::Table t;
    t.columns = {"a", "b"};
    t.rows = {{1.0, 2.0}, {3.0, std::numeric_limits<double>::infinity()}};
    std::ostringstream out;
    try {
        eou::io::write_table(out, t, eou::io::Format::Csv);
        FAIL() << "written: " << out.str();
    } catch (const eou::NumericError &e) {
        EXPECT_NE(std::string(e.what()).find("column 'b' of row 2"), std::string::npos) << e.what();
    }
    EXPECT_EQ(out.str(), "") << "nothing is written before the check";
    std::ostringstream streamed;
    eou::io::TableWriter w(streamed, eou::io::Format::Json, {}, {"x"});
    w.begin_row();
    EXPECT_THROW(w.number(std::nan("")), eou::NumericError);
}

struct Probe {
    std::vector<std::string> args;
    std::string stderr_has;
};

std::string csv_of(const std::string &header, const std::vector<std::string> &rows) {
    std::string s = header + "\n";
    for (const auto &r : rows)
        s += r + "\n";
    return s;
}

// One instance per command of the class; each once crashed, hung or printed nan/inf with exit 0.
TEST(OptionRange, OutOfRangeNumbersAreRefusedByNameThroughTheCli) {
    const std::string dir = eou::test::temp_dir();
    std::vector<std::string> rate_rows, huge_rows;
    for (int i = 0; i < 200; ++i) {
        rate_rows.push_back(std::to_string(i % 7 - 3) + "e-3");
        huge_rows.push_back(std::to_string(i % 7 - 3) + "e300");
    }
    eou::test::write_file(dir + "/log.csv", csv_of("gz_dps", rate_rows));
    eou::test::write_file(dir + "/huge.csv", csv_of("gz_dps", huge_rows));
    std::string cal =
        eou::test::read_file(source_path("tests/data/calibrate/thesis_table_III_1.csv"));
    cal.replace(cal.find("716.2084308"), 11, "1e308");
    eou::test::write_file(dir + "/cal.csv", cal);
    eou::test::write_file(dir + "/raw.csv", "md,gx_mps2,gy_mps2,gz_mps2,bx_nT,by_nT,bz_nT\n"
                                            "0,0,0,9.8,20000,0,45000\n"
                                            "10,1e200,0,9.8,20000,0,45000\n");
    const std::string ov = source_path("tests/data/overlap/");
    const std::string cl = source_path("tests/data/clearance/surveys/");
    const std::vector<std::string> overlap{
        "overlap",   "-s",    ov + "col1.csv", "-s",  ov + "col2.csv", "-m", ov + "column.yaml",
        "--spacing", "0.75m", "--min-overlap", "0.5m"};
    const std::vector<std::string> clearance{"clearance",
                                             "--reference",
                                             cl + "reference-well.csv",
                                             "--offset",
                                             cl + "01-well.csv",
                                             "-m",
                                             source_path("models/iscwsa-mwd-rev4.yaml")};
    const std::vector<std::string> batch{"batch", source_path("tests/data/batch/a0a180_hand.csv"),
                                         "--out-dir", dir + "/batch"};
    auto with = [](std::vector<std::string> a, std::vector<std::string> more) {
        a.insert(a.end(), more.begin(), more.end());
        return a;
    };
    const Probe probes[] = {
        {{"allan", "-i", dir + "/log.csv", "--rate", "1e-300"},
         "--rate: 1e-300 Hz is outside the accepted range"},
        {{"allan", "-i", dir + "/log.csv", "--rate", "inf"}, "--rate: inf Hz is outside"},
        {{"allan", "-i", dir + "/huge.csv", "--rate", "1"}, "column 'gz_dps': the deviation"},
        {{"calibrate", "-i", dir + "/cal.csv"}, "cal.csv:13: x = 1e+308 deg/s is outside"},
        {{"survey", dir + "/raw.csv"}, "raw.csv:3:4: 1e200 is outside the accepted range"},
        {{"calibrate", "-i", dir + "/cal.csv", "--rate-dps", "1e308"}, "--rate-dps: 1e+308 deg/s"},
        {with(overlap, {"--diameter", "1e300m"}), "--diameter: 1e+300 m is outside the accepted"},
        {with(overlap, {"--diameter", "0.88m", "--sigma", "1e308"}), "--sigma: 1e+308 is outside"},
        {with(clearance, {"--k", "1e308"}), "--k: 1e+308 is outside the accepted range (0, 100]"},
        {with(clearance, {"--sigma-pa", "inf"}), "--sigma-pa: inf m is outside"},
        {with(clearance, {"--step", "1e-300"}), "reference points; use a step of at least"},
        {with(clearance, {"--reference-diameter", "1e300m"}), "--reference-diameter: 1e+300 m"},
        {{"run", "-m", source_path("models/iscwsa-mwd-rev5.yaml"), "-s",
          source_path("surveys/iscwsa-1.csv"), "--sigma", "1e308"},
         "--sigma: 1e+308 is outside"},
        // A probe constant of inf once read every A0/A180 tilt as 0 (every hole vertical, exit
        // 0); an A-axis azimuth of nan failed each hole with a 180 deg dogleg.
        {with(batch, {"--probe-constant", "inf"}),
         "--probe-constant: inf is outside the accepted range (0, 1000000000]"},
        {with(batch, {"--a-axis-azimuth", "nan"}), "--a-axis-azimuth: nan deg is outside"},
        {with(batch, {"--checksum-limit", "inf"}), "--checksum-limit: inf is outside"},
        {with(batch, {"--wheel-base", "1e300"}), "--wheel-base: 1e+300 m is outside"},
        {with(batch, {"--outlier-sigma", "inf"}), "--outlier-sigma: inf is outside"},
        {{"ekf", "--scenario", source_path("tests/data/ekf/good_minimal.yaml"), "--runs", "2",
          "--seed", "-2"},
         "--seed: -2 is outside the accepted range [0, 18446744073709551615]"},
        {{"ekf", "--scenario", source_path("tests/data/ekf/good_minimal.yaml"), "--runs", "2",
          "--seed", "99999999999999999999"},
         "--seed: 99999999999999999999 is outside"},
    };
    for (const auto &p : probes) {
        const auto r = run_cli(p.args);
        const std::string what = p.args[0] + " " + p.args.back();
        EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
        EXPECT_NE(r.err.find(p.stderr_has), std::string::npos) << what << "\n" << r.err;
        EXPECT_EQ(r.out, "") << what << ": output on error";
    }
}

// Counts and indices from options and files: no wrap-around, no saturation, no undefined
// float-to-int conversion. "--shard 1/-1" once read as shard 1 of 2^64-1 (every offset silently
// dropped, exit 0); a .COF degree of 1e300 was cast to int before its range was checked.
TEST(OptionRange, CountsAndIndicesRefuseOverflow) {
    const std::string dir = eou::test::temp_dir();
    const std::string cl = source_path("tests/data/clearance/surveys/");
    const std::vector<std::string> clearance{"clearance",
                                             "--reference",
                                             cl + "reference-well.csv",
                                             "--offset",
                                             cl + "01-well.csv",
                                             "-m",
                                             source_path("models/iscwsa-mwd-rev4.yaml")};
    for (const char *shard :
         {"1/-1", "-1/2", "+1/2", "1/2000000", "1/18446744073709551617", "1/"}) {
        auto a = clearance;
        a.insert(a.end(), {"--shard", shard});
        const auto r = run_cli(a);
        EXPECT_EQ(r.exit_code, 2) << shard << "\n" << r.err;
        EXPECT_NE(r.err.find("--shard: \"" + std::string(shard) + "\" is not a shard"),
                  std::string::npos)
            << r.err;
        EXPECT_EQ(r.out, "");
    }
    auto a = clearance;
    a.insert(a.end(), {"--shard", "1/1"});
    EXPECT_EQ(run_cli(a).exit_code, 0);
    for (const char *cmd : {"compare", "clearance", "batch"}) {
        std::vector<std::string> args;
        if (std::string(cmd) == "compare")
            args = {"compare",
                    "-m",
                    source_path("models/iscwsa-mwd-rev5.yaml"),
                    "-s",
                    source_path("surveys/iscwsa-1.csv"),
                    "-t",
                    "h=5m"};
        else if (std::string(cmd) == "clearance")
            args = clearance;
        else
            args = {"batch", source_path("tests/data/batch/disp_hand.csv"), "-d", dir};
        args.insert(args.end(), {"--jobs", "4294967295"});
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
        EXPECT_NE(r.err.find("--jobs: 4294967295 is outside the accepted range [0, 1024]"),
                  std::string::npos)
            << cmd << "\n"
            << r.err;
    }
    const std::string cof = eou::test::read_file(source_path("models/magnetic/WMM2025.COF"));
    eou::test::write_file(dir + "/bad.COF",
                          cof.substr(0, cof.find('\n') + 1) +
                              "  1e300  0  -29351.8       0.0       12.0        0.0\n");
    const auto r = run_cli({"magref", "--lat", "10", "--lon", "10", "--date", "2026-01-01",
                            "--magnetic-model", dir + "/bad.COF"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("bad.COF:2:3: degree n must be an integer in [1, 13]"), std::string::npos)
        << r.err;
}

} // namespace
