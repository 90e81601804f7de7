// eou batch: end-to-end through the binary. Model: tests/data/batch/probe.yaml.
// Sites are generated with scripts/make-logs (fixed seed).
#include "cli/batch_driver.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

using eou::test::read_csv;
using eou::test::read_file;
using eou::test::run_cli;
using eou::test::source_path;
using eou::test::temp_dir;
using eou::test::write_file;
namespace fs = std::filesystem;

const std::string kModel = "tests/data/batch/probe.yaml";

void make_logs(const std::string& dir, const std::string& args) {
    const std::string cmd = "bash " + source_path("scripts/make-logs") + " --out '" + dir + "' " + args + " 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

int row_of(const eou::test::CsvTable& t, const std::string& hole) {
    const int c = t.column("hole");
    for (std::size_t i = 0; i < t.rows.size(); ++i)
        if (t.rows[i][static_cast<std::size_t>(c)] == hole) return static_cast<int>(i);
    return -1;
}

TEST(Batch, HandLogsAllFormatsAndSummary) {
    const std::string out = temp_dir();
    const auto r = run_cli({"batch", "tests/data/batch/disp_hand.csv", "tests/data/batch/disp_hand_cm.csv",
                            "tests/data/batch/a0a180_hand.csv", "--model", kModel, "--out-dir", out,
                            "--tolerance", "h=1:75", "--format", "md", "--jobs", "2"});
    ASSERT_EQ(r.exit_code, 1) << "P7 leans 0.04 (1:25) between 1 and 2.5 m: fails 1:75\n" << r.err;
    const auto s = read_csv(out + "/summary.csv");
    ASSERT_EQ(s.rows.size(), 3u);
    EXPECT_EQ(s.rows[0][s.column("hole")], "D1") << "sorted by hole";
    EXPECT_EQ(s.rows[1][s.column("hole")], "D1cm");
    EXPECT_EQ(s.rows[2][s.column("hole")], "P7");
    EXPECT_EQ(s.rows[2][s.column("format")], "a0a180");
    EXPECT_EQ(s.rows[0][s.column("date")], "2026-03-01");
    EXPECT_EQ(s.rows[0][s.column("stations")], "8");
    // D1 toe: logged displacement (A, B) = (5, -5) mm, A = north -> offset 7.071 mm.
    EXPECT_NEAR(std::stod(s.rows[0][s.column("north_toe")]), 0.005, 1e-6) << "min curvature + 6 digits";
    EXPECT_NEAR(std::stod(s.rows[0][s.column("east_toe")]), -0.005, 1e-6);
    EXPECT_NEAR(std::stod(s.rows[0][s.column("verticality")]), 3.5 / std::hypot(0.005, 0.005), 0.1);
    EXPECT_EQ(s.rows[0][s.column("verdict")], "pass");
    EXPECT_EQ(s.rows[2][s.column("checksum_mean_a")], "20");
    EXPECT_EQ(s.rows[2][s.column("verdict")], "FAIL");
    EXPECT_TRUE(fs::exists(out + "/summary.md"));
    EXPECT_TRUE(fs::exists(out + "/D1.md"));
    const std::string hole = read_file(out + "/D1.csv");
    EXPECT_NE(hole.find("# site: Test site Hamburg"), std::string::npos) << "metadata echoed";
    EXPECT_NE(hole.find("# probe_serial: P-1234"), std::string::npos);
}

// A batch row equals `eou run` on the converted survey (the md, inc, azi columns of the
// per-hole table, fed back as a survey CSV). inc/azi are printed with 10 significant digits,
// so positions and covariances agree to ~1e-10 relative (tolerance 1e-8 relative + 1e-12 abs,
// m and m²); axis_2/axis_3 of this cigar-shaped ellipsoid (cov_vv/cov_nn ~ 1e3) amplify that
// input rounding to ~2e-6 relative (tolerance 1e-5). On the same survey file, batch and run
// write identical numbers (second half of the test).
TEST(Batch, HoleTableEqualsEouRunOnTheConvertedSurvey) {
    const std::string out = temp_dir();
    ASSERT_EQ(run_cli({"batch", "tests/data/batch/a0a180_hand.csv", "--model", kModel, "--out-dir", out}).exit_code, 0);
    const auto b = read_csv(out + "/P7.csv");
    std::string survey = "md,inc,azi\n";
    for (const auto& row : b.rows) survey += row[0] + "," + row[1] + "," + row[2] + "\n";
    write_file(out + "/conv.csv", survey);
    const auto run = run_cli({"run", "--model", kModel, "--survey", out + "/conv.csv", "--output", out + "/run.csv"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto r = read_csv(out + "/run.csv");
    ASSERT_EQ(r.rows.size(), b.rows.size());
    // Every column of the hole table but `flags` is a column of run's table (which also has the
    // ellipsoid axis directions).
    ASSERT_EQ(b.columns.size(), 22u);
    ASSERT_EQ(b.columns.back(), "flags");
    for (std::size_t bc = 0; bc + 1 < b.columns.size(); ++bc) {
        const int rc = r.column(b.columns[bc]);
        ASSERT_GE(rc, 0) << b.columns[bc];
        const auto c = static_cast<std::size_t>(rc);
        // axis_2 and axis_3 of a near-vertical station are a nearly degenerate pair: the 10-digit
        // inc/azi of the converted survey split it by ~sqrt(rounding). Their sum of squares
        // (trace minus the first eigenvalue) is smooth and is compared below instead.
        if (b.columns[bc] == "axis_2" || b.columns[bc] == "axis_3") continue;
        for (std::size_t i = 0; i < r.rows.size(); ++i) {
            const double x = std::stod(r.rows[i][c]), y = std::stod(b.rows[i][bc]);
            EXPECT_NEAR(x, y, 1e-12 + 1e-8 * std::abs(x)) << b.columns[bc] << " row " << i;
        }
    }
    {
        const auto r2 = static_cast<std::size_t>(r.column("axis_2")), r3 = static_cast<std::size_t>(r.column("axis_3"));
        const auto b2c = static_cast<std::size_t>(b.column("axis_2")), b3c = static_cast<std::size_t>(b.column("axis_3"));
        for (std::size_t i = 0; i < r.rows.size(); ++i) {
            const double x = std::pow(std::stod(r.rows[i][r2]), 2) + std::pow(std::stod(r.rows[i][r3]), 2);
            const double y = std::pow(std::stod(b.rows[i][b2c]), 2) + std::pow(std::stod(b.rows[i][b3c]), 2);
            EXPECT_NEAR(x, y, 1e-20 + 1e-8 * x) << "axis_2^2 + axis_3^2 row " << i;
        }
    }
    const std::string out2 = temp_dir();
    ASSERT_EQ(run_cli({"batch", out + "/conv.csv", "--model", kModel, "--out-dir", out2}).exit_code, 0);
    const auto b2 = read_csv(out2 + "/conv.csv");
    for (std::size_t i = 0; i < r.rows.size(); ++i)
        for (std::size_t bc = 0; bc + 1 < b2.columns.size(); ++bc)
            EXPECT_EQ(r.rows[i][static_cast<std::size_t>(r.column(b2.columns[bc]))], b2.rows[i][bc])
                << b2.columns[bc] << " row " << i;
}

TEST(Batch, DeterministicAcrossJobs) {
    const std::string site = temp_dir();
    make_logs(site, "--holes 24 --readings 30 --format mixed --repeats 3 --seed 7");
    const std::string o1 = temp_dir(), o2 = temp_dir();
    const auto r1 = run_cli({"batch", site, "--model", kModel, "--out-dir", o1, "--jobs", "1"});
    const auto r2 = run_cli({"batch", site, "--model", kModel, "--out-dir", o2, "--jobs", "2"});
    ASSERT_EQ(r1.exit_code, 0) << r1.err;
    ASSERT_EQ(r2.exit_code, 0) << r2.err;
    EXPECT_EQ(read_file(o1 + "/summary.csv"), read_file(o2 + "/summary.csv"));
    EXPECT_EQ(read_file(o1 + "/H00024.csv"), read_file(o2 + "/H00024.csv"));
    const auto s = read_csv(o1 + "/summary.csv");
    EXPECT_EQ(s.rows.size(), 24u) << "the 3 repeat holes are fused into one row each";
    const int h = row_of(s, "H00024");
    ASSERT_GE(h, 0);
    EXPECT_EQ(std::count(s.rows[h][s.column("file")].begin(), s.rows[h][s.column("file")].end(), ';'), 2);
    EXPECT_NE(read_file(o1 + "/H00024.csv").find("# fusion: 3 logs, inverse-variance"), std::string::npos);
}

TEST(Batch, CorruptedFileOutlierAndOutOfTolerance) {
    const std::string site = temp_dir();
    make_logs(site, "--holes 10 --readings 40 --bad 1 --outliers 1 --steep 1 --seed 3");
    const std::string out = temp_dir();
    const auto r = run_cli({"batch", site, "--model", kModel, "--out-dir", out, "--tolerance", "h=1:75"});
    EXPECT_EQ(r.exit_code, 2) << "a file could not be read";
    EXPECT_NE(r.err.find("H00001.csv:27:"), std::string::npos) << r.err;
    const auto s = read_csv(out + "/summary.csv");
    ASSERT_EQ(s.rows.size(), 10u) << "the bad file does not stop the batch";
    EXPECT_EQ(s.rows[0][s.column("verdict")], "error");
    EXPECT_NE(s.rows[0][s.column("error")].find("H00001.csv:27:"), std::string::npos);
    EXPECT_GE(std::stoi(s.rows[1][s.column("flagged")]), 1) << "checksum spike flagged";
    EXPECT_EQ(s.rows[2][s.column("verdict")], "FAIL") << "1:30 lean fails 1:75";
    // Without the bad file: exit 1 (a tolerance fails).
    fs::remove(site + "/H00001.csv");
    const auto r2 = run_cli({"batch", site, "--model", kModel, "--out-dir", temp_dir(), "--tolerance", "h=1:75"});
    EXPECT_EQ(r2.exit_code, 1) << r2.err;
}

TEST(Batch, EmptyDirectoryIsAnError) {
    const std::string dir = temp_dir();
    const auto r = run_cli({"batch", dir, "--model", kModel, "--out-dir", temp_dir()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("no log files found"), std::string::npos) << r.err;
}

// Hole IDs that sanitise to one file name: each hole keeps its own table (the first in hole
// order takes the plain name, the others "-2", "-3"), the same whatever --jobs is.
TEST(Batch, HoleIdsSharingAFileNameDoNotOverwriteEachOther) {
    const std::string log = read_file(source_path("tests/data/batch/disp_hand.csv"));
    const std::string site = temp_dir();
    const std::vector<std::string> ids = {"X/1", "X_1", "X 1"};
    for (std::size_t i = 0; i < ids.size(); ++i) {
        std::string text = log;
        text.replace(text.find("# hole: D1"), 10, "# hole: " + ids[i]);
        // Distinct data per hole: the toe reading of A, in mm.
        text += "4.0," + std::to_string(10 * (i + 1)) + ",0\n";
        write_file(site + "/log" + std::to_string(i) + ".csv", text);
    }
    const std::string o1 = temp_dir(), o2 = temp_dir();
    const auto r1 = run_cli({"batch", site, "--model", kModel, "--out-dir", o1, "--jobs", "1"});
    const auto r2 = run_cli({"batch", site, "--model", kModel, "--out-dir", o2, "--jobs", "3"});
    ASSERT_EQ(r1.exit_code, 0) << r1.err;
    ASSERT_EQ(r2.exit_code, 0) << r2.err;
    // Hole order: "X 1" < "X/1" < "X_1" (bytes).
    const std::vector<std::pair<std::string, std::string>> expect = {
        {"X_1.csv", "X 1"}, {"X_1-2.csv", "X/1"}, {"X_1-3.csv", "X_1"}};
    for (const auto& [file, hole] : expect) {
        ASSERT_TRUE(fs::exists(o1 + "/" + file)) << file;
        const std::string t = read_file(o1 + "/" + file);
        EXPECT_NE(t.find("# hole: " + hole + "\n"), std::string::npos) << file << "\n" << t;
        EXPECT_EQ(t, read_file(o2 + "/" + file)) << file;
    }
    const auto s = read_csv(o1 + "/summary.csv");
    ASSERT_EQ(s.rows.size(), 3u);
    EXPECT_NE(read_file(o1 + "/X_1-2.csv").find("# output: X_1-2.csv"), std::string::npos);
    EXPECT_EQ(read_file(o1 + "/X_1.csv").find("# output:"), std::string::npos);
}

// The names themselves: deterministic, distinct, within kMaxHoleFileName, never "summary".
TEST(Batch, HoleOutputNamesDistinctBoundedAndStable) {
    using eou::cli::hole_output_names;
    EXPECT_EQ(hole_output_names({"A1", "B2"}), (std::vector<std::string>{"A1", "B2"}));
    EXPECT_EQ(hole_output_names({"X 1", "X/1", "X_1", "X_1-2"}),
              (std::vector<std::string>{"X_1", "X_1-3", "X_1-4", "X_1-2"}));
    EXPECT_EQ(hole_output_names({"summary"}), (std::vector<std::string>{"summary-2"}));
    const std::string long_a(300, 'a'), long_b = std::string(299, 'a') + "b";
    const auto n = hole_output_names({long_a, long_b});
    ASSERT_EQ(n.size(), 2u);
    EXPECT_NE(n[0], n[1]) << "a hash of the whole ID keeps long IDs apart";
    for (const auto& x : n) {
        EXPECT_EQ(x.size(), eou::cli::kMaxHoleFileName);
        EXPECT_EQ(x.substr(0, 183), std::string(183, 'a'));
    }
    EXPECT_EQ(n, hole_output_names({long_a, long_b})) << "stable";
}

// A 300-byte "# hole:" ID and a 250-byte file name: neither fails for the temporary's suffix,
// and neither stops the batch.
TEST(Batch, LongHoleIdsAndFileNamesAreWritten) {
    const std::string log = read_file(source_path("tests/data/batch/disp_hand.csv"));
    const std::string site = temp_dir();
    std::string text = log;
    const std::string long_id(300, 'L');
    text.replace(text.find("# hole: D1"), 10, "# hole: " + long_id);
    write_file(site + "/long.csv", text);
    const std::string id250(246, 'M'); // 246 + ".csv": a 250-byte name
    text = log;
    text.replace(text.find("# hole: D1"), 10, "# hole: " + id250);
    write_file(site + "/" + std::string(246, 'f') + ".csv", text);
    write_file(site + "/ok.csv", log);
    const std::string out = temp_dir();
    const auto r = run_cli({"batch", site, "--model", kModel, "--out-dir", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto s = read_csv(out + "/summary.csv");
    ASSERT_EQ(s.rows.size(), 3u);
    for (const auto& row : s.rows) EXPECT_EQ(row[s.column("error")], "");
    const std::string name = eou::cli::bounded_hole_file_name(long_id) + ".csv";
    EXPECT_EQ(name.size(), 204u);
    ASSERT_TRUE(fs::exists(out + "/" + name));
    EXPECT_NE(read_file(out + "/" + name).find("# hole: " + long_id), std::string::npos);
    EXPECT_TRUE(fs::exists(out + "/" + eou::cli::bounded_hole_file_name(id250) + ".csv"));
    EXPECT_TRUE(fs::exists(out + "/D1.csv"));
}

} // namespace
