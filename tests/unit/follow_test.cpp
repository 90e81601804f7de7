// eou run --follow (docs/cli.md "Following a survey"): stations fed through a pipe one line at a
// time, each row awaited before the next line is written (the wait has a generous timeout that
// only guards against a hang; nothing here measures time); the followed rows byte-identical to a
// batch run of the finished file; --on-error stop|skip; a growing file with --idle-timeout;
// --tolerance alerts and --alert-exec; --offset clearance columns and alerts.
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace {

using eou::test::read_file;
using eou::test::run_cli;
using eou::test::source_path;

constexpr int kHangGuardMs = 60000; // only against a hang

// The eou binary with its stdin, stdout and stderr on pipes.
class Eou {
public:
    // The eou binary with `args`, or with shell = true, /bin/sh -c args[0] (a pipeline).
    explicit Eou(const std::vector<std::string> &args, bool shell = false) {
        int in[2], out[2], err[2];
        if (::pipe(in) || ::pipe(out) || ::pipe(err))
            throw std::runtime_error("pipe");
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_adddup2(&fa, in[0], 0);
        posix_spawn_file_actions_adddup2(&fa, out[1], 1);
        posix_spawn_file_actions_adddup2(&fa, err[1], 2);
        for (int fd : {in[0], in[1], out[0], out[1], err[0], err[1]})
            posix_spawn_file_actions_addclose(&fa, fd);
        posix_spawn_file_actions_addchdir_np(&fa, EOU_SOURCE_DIR);
        const std::string program = shell ? "/bin/sh" : EOU_BINARY;
        std::vector<std::string> argv_s{program};
        if (shell)
            argv_s.push_back("-c");
        argv_s.insert(argv_s.end(), args.begin(), args.end());
        std::vector<char *> argv;
        for (auto &a : argv_s)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        if (::posix_spawn(&pid_, program.c_str(), &fa, nullptr, argv.data(), environ) != 0)
            throw std::runtime_error("spawn");
        posix_spawn_file_actions_destroy(&fa);
        ::close(in[0]);
        ::close(out[1]);
        ::close(err[1]);
        in_ = in[1];
        out_ = out[0];
        err_ = err[0];
    }
    ~Eou() {
        close_stdin();
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
        ::close(out_);
        ::close(err_);
    }
    void write(const std::string &s) {
        ASSERT_EQ(::write(in_, s.data(), s.size()), static_cast<ssize_t>(s.size()));
    }
    void close_stdin() {
        if (in_ >= 0)
            ::close(in_);
        in_ = -1;
    }
    // Reads stdout until `done(out)` holds; false after the hang guard or at the end of stdout.
    template <class Pred> bool wait_out(Pred done) {
        const auto until =
            std::chrono::steady_clock::now() + std::chrono::milliseconds(kHangGuardMs);
        while (!done(out)) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                                  until - std::chrono::steady_clock::now())
                                  .count();
            if (left <= 0)
                return false;
            pollfd p{out_, POLLIN, 0};
            if (::poll(&p, 1, static_cast<int>(left)) <= 0)
                continue;
            char buf[65536];
            const ssize_t got = ::read(out_, buf, sizeof buf);
            if (got <= 0)
                return done(out);
            out.append(buf, static_cast<std::size_t>(got));
        }
        return true;
    }
    // Reads stdout and stderr to their ends and returns the exit code.
    int finish() {
        wait_out([](const std::string &) { return false; });
        char buf[65536];
        ssize_t got;
        while ((got = ::read(err_, buf, sizeof buf)) > 0)
            err.append(buf, static_cast<std::size_t>(got));
        int status = 0;
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::string out, err;

private:
    pid_t pid_ = -1;
    int in_ = -1, out_ = -1, err_ = -1;
};

// The data rows of a CSV station table: the lines after the column line.
std::vector<std::string> rows_of(const std::string &csv) {
    std::vector<std::string> rows;
    std::istringstream in(csv);
    std::string line;
    bool columns = false;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        if (!columns) {
            columns = true;
            continue;
        }
        rows.push_back(line);
    }
    return rows;
}

std::size_t complete_rows(const std::string &out) {
    const std::size_t end = out.rfind('\n');
    return end == std::string::npos ? 0 : rows_of(out.substr(0, end + 1)).size();
}

// The survey split into its leading lines (metadata, header) and its data lines.
struct Lines {
    std::string head;
    std::vector<std::string> data;
};
Lines survey_lines(const std::string &path) {
    Lines l;
    std::istringstream in(read_file(source_path(path)));
    std::string line;
    bool header = false;
    while (std::getline(in, line)) {
        if (!header) {
            l.head += line + '\n';
            if (!line.empty() && line[0] != '#')
                header = true;
            continue;
        }
        l.data.push_back(line + '\n');
    }
    return l;
}

// Writes the header, then each data line, and waits (generous timeout) for that line's row to
// be out before writing the next: the rows of a followed run are written as their lines arrive.
::testing::AssertionResult feed_line_by_line(Eou &e, const Lines &s, const char *hint = "") {
    e.write(s.head);
    for (std::size_t k = 0; k < s.data.size(); ++k) {
        e.write(s.data[k]);
        if (!e.wait_out([&](const std::string &o) { return complete_rows(o) == k + 1; }))
            return ::testing::AssertionFailure() << "row " << k + 1
                                                 << " not written after its line" << hint
                                                 << "; output so far:\n" << e.out;
    }
    return ::testing::AssertionSuccess();
}

TEST(FollowCli, EachRowIsOutBeforeTheNextLineIsWrittenAndRowsEqualBatch) {
    for (const char *model : {"models/iscwsa-mwd-rev5.yaml", "models/owsg-gyro-ns-ct.yaml"}) {
        SCOPED_TRACE(model);
        const Lines s = survey_lines("surveys/iscwsa-1.csv");
        ASSERT_GT(s.data.size(), 50u);
        Eou e({"run", "--follow", "--model", model, "--survey", "-", "--tolerance", "h=1:300"});
        ASSERT_TRUE(feed_line_by_line(e, s));
        e.close_stdin();
        EXPECT_EQ(e.finish(), 1) << e.err; // the tolerance is exceeded: exit 1 as in batch
        const auto batch = run_cli({"run", "--model", model, "--survey", "surveys/iscwsa-1.csv",
                                    "--tolerance", "h=1:300"});
        EXPECT_EQ(batch.exit_code, 1) << batch.err;
        const auto want = rows_of(batch.out);
        ASSERT_EQ(want.size(), s.data.size());
        EXPECT_EQ(rows_of(e.out), want);
        // The same alert lines, once per tolerance, in both.
        EXPECT_NE(e.err.find("eou: alert: <stdin>:"), std::string::npos) << e.err;
        EXPECT_NE(batch.err.find("eou: alert: surveys/iscwsa-1.csv:"), std::string::npos);
    }
}

// A survey program (docs/survey-program.md): the arriving station is in the leg whose range
// contains its MD; each row is out before the next line, and the rows equal batch, across the
// leg boundaries (1500 m, 4000 m) and a tool change (Rev 5 -> Rev 4 -> Rev 5).
TEST(FollowCli, SurveyProgramRowsAreOutPerLineAndEqualBatch) {
    const std::vector<std::string> legs = {"--leg", "models/iscwsa-mwd-rev5.yaml:1500", "--leg",
                                           "models/iscwsa-mwd-rev4.yaml:4000", "--leg",
                                           "models/iscwsa-mwd-rev5.yaml:end"};
    const Lines s = survey_lines("surveys/iscwsa-1.csv");
    std::vector<std::string> args = {"run", "--follow", "--survey", "-"};
    args.insert(args.end(), legs.begin(), legs.end());
    Eou e(args);
    ASSERT_TRUE(feed_line_by_line(e, s));
    e.close_stdin();
    ASSERT_EQ(e.finish(), 0) << e.err;
    std::vector<std::string> bargs = {"run", "--survey", "surveys/iscwsa-1.csv"};
    bargs.insert(bargs.end(), legs.begin(), legs.end());
    const auto batch = run_cli(bargs);
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
}

TEST(FollowCli, PerTermRowsEqualBatch) {
    const std::string text = read_file(source_path("surveys/iscwsa-1.csv"));
    Eou e({"run", "--follow", "--per-term", "--model", "models/iscwsa-mwd-rev4.yaml", "--survey",
           "-"});
    e.write(text);
    e.close_stdin();
    ASSERT_EQ(e.finish(), 0) << e.err;
    const auto batch = run_cli({"run", "--per-term", "--model", "models/iscwsa-mwd-rev4.yaml",
                                "--survey", "surveys/iscwsa-1.csv"});
    ASSERT_EQ(batch.exit_code, 0);
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
    EXPECT_GT(rows_of(e.out).size(), 100u);
}

TEST(FollowCli, BadLineStopsWithItsLocationAndKeepsTheRowsWritten) {
    const Lines s = survey_lines("surveys/iscwsa-1.csv");
    Eou e({"run", "--follow", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-"});
    e.write(s.head);
    for (std::size_t k = 0; k < 5; ++k)
        e.write(s.data[k]);
    ASSERT_TRUE(e.wait_out([](const std::string &o) { return complete_rows(o) == 5; })) << e.out;
    e.write("1e9,abc,0,0\n"); // line 17 of the stream: 11 leading lines + 5 rows + this
    for (std::size_t k = 5; k < 8; ++k)
        e.write(s.data[k]);
    e.close_stdin();
    EXPECT_EQ(e.finish(), 2);
    EXPECT_NE(e.err.find("eou: error: <stdin>:17:5: column 'inc_deg': cannot parse \"abc\""),
              std::string::npos)
        << e.err;
    EXPECT_EQ(rows_of(e.out).size(), 5u) << "the rows before the bad line stay";
}

// The same in one burst: the good lines read together with the bad one are still computed and
// written before the run stops.
TEST(FollowCli, BadLineInABurstKeepsTheRowsBeforeIt) {
    const Lines s = survey_lines("surveys/iscwsa-1.csv");
    std::string burst = s.head;
    for (std::size_t k = 0; k < 5; ++k) burst += s.data[k];
    burst += "1e9,abc,0,0\n";
    for (std::size_t k = 5; k < 8; ++k) burst += s.data[k];
    for (const char* out : {"-", "file"}) {
        SCOPED_TRACE(out);
        const std::string path = eou::test::temp_dir() + "/rows.csv";
        Eou e({"run", "--follow", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-",
               "-o", std::string(out) == "-" ? "-" : path});
        e.write(burst);
        e.close_stdin();
        EXPECT_EQ(e.finish(), 2);
        EXPECT_NE(e.err.find("<stdin>:17:5: column 'inc_deg'"), std::string::npos) << e.err;
        const std::string written = std::string(out) == "-" ? e.out : read_file(path);
        EXPECT_EQ(rows_of(written).size(), 5u) << written;
    }
}

TEST(FollowCli, SkipGoesOnAfterABadLine) {
    const Lines s = survey_lines("surveys/iscwsa-1.csv");
    std::string fed = s.head, good = s.head;
    for (std::size_t k = 0; k < s.data.size(); ++k) {
        if (k == 10)
            fed += "5,1,2,3\n"; // MD not increasing
        fed += s.data[k];
        good += s.data[k];
    }
    Eou e({"run", "--follow", "--on-error", "skip", "--model", "models/iscwsa-mwd-rev5.yaml",
           "--survey", "-"});
    e.write(fed);
    e.close_stdin();
    ASSERT_EQ(e.finish(), 0) << e.err;
    EXPECT_NE(e.err.find("eou: warning: <stdin>:22:1: MD = 5 is not greater"), std::string::npos)
        << e.err;
    EXPECT_NE(e.err.find("(row skipped: --on-error skip)"), std::string::npos);
    const auto batch =
        run_cli({"run", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-"}, good);
    ASSERT_EQ(batch.exit_code, 0);
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
    // The batch run with --on-error skip gives the same rows and warning.
    const auto skipped = run_cli(
        {"run", "--on-error", "skip", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-"},
        fed);
    EXPECT_EQ(skipped.exit_code, 0);
    EXPECT_EQ(rows_of(skipped.out), rows_of(batch.out));
    EXPECT_NE(skipped.err.find("<stdin>:22:1: MD = 5"), std::string::npos) << skipped.err;
}

TEST(FollowCli, GrowingFileIsFollowedUntilTheIdleTimeout) {
    const Lines s = survey_lines("surveys/iscwsa-1.csv");
    const std::string path = eou::test::temp_dir() + "/growing.csv";
    {
        std::ofstream f(path);
        f << s.head << s.data[0] << s.data[1];
    }
    Eou e({"run", "--follow", "--idle-timeout", "1", "--model", "models/iscwsa-mwd-rev5.yaml",
           "--survey", path});
    ASSERT_TRUE(e.wait_out([](const std::string &o) { return complete_rows(o) == 2; })) << e.out;
    for (std::size_t k = 2; k < 6; ++k) {
        {
            std::ofstream f(path, std::ios::app);
            f << s.data[k];
        }
        ASSERT_TRUE(e.wait_out([&](const std::string &o) { return complete_rows(o) == k + 1; }))
            << "appended line " << k << " not followed:\n"
            << e.out;
    }
    EXPECT_EQ(e.finish(), 0) << e.err; // ends by itself once the file stops growing
    EXPECT_NE(e.err.find("--idle-timeout"), std::string::npos) << e.err;
    std::string part = s.head;
    for (std::size_t k = 0; k < 6; ++k)
        part += s.data[k];
    const auto batch =
        run_cli({"run", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-"}, part);
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
}

TEST(FollowCli, AlertExecRunsTheCommandWithTheAlert) {
    const std::string dir = eou::test::temp_dir();
    const std::string text = read_file(source_path("surveys/iscwsa-1.csv"));
    Eou e({"run", "--follow", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-",
           "--tolerance", "h=50cm", "--tolerance", "tvd=1:100000", "--alert-exec",
           "echo \"$EOU_ALERT_TOLERANCE $EOU_ALERT_LINE\" >> '" + dir + "/alerts'"});
    e.write(text);
    e.close_stdin();
    EXPECT_EQ(e.finish(), 1) << e.err;
    std::string alerts;
    for (int i = 0; i < kHangGuardMs / 10; ++i) {
        std::ifstream f(dir + "/alerts");
        std::stringstream ss;
        ss << f.rdbuf();
        alerts = ss.str();
        if (std::count(alerts.begin(), alerts.end(), '\n') == 2)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_NE(alerts.find("h=50cm "), std::string::npos) << alerts;
    EXPECT_NE(alerts.find("tvd=1:100000 "), std::string::npos) << alerts;
    const std::string last = rows_of(e.out).back();
    EXPECT_NE(last.find(",exceeded h=50cm tvd=1:100000"), std::string::npos) << last;
}

// A raw log (docs/raw-survey.md §1) of a building hole: accelerometer in g, magnetometer in nT.
std::string raw_log(int stations) {
    std::ostringstream s;
    s.precision(12);
    s << "# latitude_deg: 60\nmd,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n";
    for (int k = 0; k < stations; ++k) {
        const double inc = 0.02 * k; // rad
        s << 30 * k << ',' << std::sin(inc) << ',' << 0.1 * std::sin(inc) << ',' << std::cos(inc)
          << ",20000,5000,45000\n";
    }
    return s.str();
}

std::vector<std::string> data_lines(const std::string &text, std::string &head) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    std::string line;
    bool header = false;
    while (std::getline(in, line)) {
        if (!header) {
            head += line + '\n';
            if (!line.empty() && line[0] != '#')
                header = true;
        } else {
            lines.push_back(line + '\n');
        }
    }
    return lines;
}

TEST(FollowCli, SurveyFollowWritesEachStationBeforeTheNextReading) {
    const std::string log = raw_log(40);
    std::string head;
    const auto lines = data_lines(log, head);
    Eou e({"survey", "--follow", "-", "--declination", "4"});
    e.write(head);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        e.write(lines[k]);
        ASSERT_TRUE(e.wait_out([&](const std::string &o) { return complete_rows(o) == k + 1; }))
            << "station " << k + 1 << " not written after its reading:\n"
            << e.out;
    }
    e.close_stdin();
    EXPECT_EQ(e.finish(), 0) << e.err;
    const auto batch = run_cli({"survey", "-", "--declination", "4"}, log);
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
}

TEST(FollowCli, SurveyFollowPipedIntoRunFollowGivesEachRowInTurn) {
    const std::string log = raw_log(40);
    std::string head;
    const auto lines = data_lines(log, head);
    const std::string params =
        " --latitude 60 --gravity 9.80665 --btotal 50000 --dip 72 --declination 4";
    const std::string eou = std::string("'") + EOU_BINARY + "'";
    Eou e({eou + " survey --follow - --declination 4 | " + eou +
           " run --follow --model models/iscwsa-mwd-rev5.yaml --survey -" + params},
          true);
    e.write(head);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        e.write(lines[k]);
        ASSERT_TRUE(e.wait_out([&](const std::string &o) { return complete_rows(o) == k + 1; }))
            << "row " << k + 1 << " not through the pipeline:\n"
            << e.out;
    }
    e.close_stdin();
    EXPECT_EQ(e.finish(), 0) << e.err;
    const auto stations = run_cli({"survey", "-", "--declination", "4"}, log);
    ASSERT_EQ(stations.exit_code, 0);
    const auto batch = run_cli({"run", "--model", "models/iscwsa-mwd-rev5.yaml", "--survey", "-",
                                "--latitude", "60", "--gravity", "9.80665", "--btotal", "50000",
                                "--dip", "72", "--declination", "4"},
                               stations.out);
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
}

// Without --follow eou survey streams as well (in blocks, not per line): from a pipe that is
// still open its rows come out long before the input ends, and they equal the rows of the
// whole log. The log (~2.7 MB) is larger than the blocks the reader reads (1 MiB) and the
// writer writes (64 KiB), so a command that read the whole log first would write nothing here
// until stdin closed (the wait's hang guard would fail the test).
TEST(FollowCli, PlainSurveyWritesRowsBeforeItsInputEnds) {
    const std::string log = raw_log(45000);
    std::string head;
    const auto lines = data_lines(log, head);
    const std::size_t first = 40000; // written before any row is awaited
    Eou e({"survey", "-", "--declination", "4"});
    // One writer: the first lines, then (once a row has been seen, or the wait has given up)
    // the rest and the end of the input. Stdout is read meanwhile, so neither side can block.
    std::atomic<bool> go{false};
    std::thread writer([&] {
        e.write(head);
        for (std::size_t k = 0; k < lines.size(); ++k) {
            if (k == first)
                while (!go)
                    std::this_thread::sleep_for(std::chrono::milliseconds(1));
            e.write(lines[k]);
        }
        e.close_stdin();
    });
    const bool rows_early = e.wait_out([](const std::string &o) { return complete_rows(o) > 0; });
    const bool counts_early = e.out.find("# stations:") != std::string::npos;
    go = true;
    const int code = e.finish();
    writer.join();
    EXPECT_TRUE(rows_early) << "no row written while the input was still open";
    EXPECT_FALSE(counts_early) << "the counts close the table";
    EXPECT_EQ(code, 0) << e.err;
    EXPECT_NE(e.out.find("\n# stations: 45000 read, 0 failed QC\n"), std::string::npos);
    const auto whole = run_cli({"survey", "-", "--declination", "4"}, log);
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    EXPECT_EQ(e.out, whole.out);
}

// ---- --offset: live clearance (docs/clearance.md §10) --------------------------------------

// The ISCWSA clearance set (tests/data/clearance/README.md): the reference and offsets 01-03.
const char *kClearanceModel = "tests/data/clearance/iscwsa-mwd-rev4-clearance-set.yaml";
const char *kClearanceRef = "tests/data/clearance/surveys/reference-well.csv";
const std::vector<std::string> kClearanceOffsets = {"tests/data/clearance/surveys/01-well.csv",
                                                    "tests/data/clearance/surveys/02-well.csv",
                                                    "tests/data/clearance/surveys/03-well.csv"};

std::vector<std::string> split_csv(const std::string &line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ','))
        cells.push_back(cell);
    if (!line.empty() && line.back() == ',')
        cells.emplace_back();
    return cells;
}

// A CSV table: its column line and data rows, cells split.
struct Csv {
    std::vector<std::string> columns;
    std::vector<std::vector<std::string>> rows;
    std::size_t col(const std::string &name) const {
        const auto it = std::find(columns.begin(), columns.end(), name);
        if (it == columns.end())
            throw std::runtime_error("no column " + name);
        return static_cast<std::size_t>(it - columns.begin());
    }
};
Csv parse_csv(const std::string &text) {
    Csv c;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        if (c.columns.empty())
            c.columns = split_csv(line);
        else
            c.rows.push_back(split_csv(line));
    }
    return c;
}

std::vector<std::string> offset_args() {
    std::vector<std::string> a;
    for (const auto &o : kClearanceOffsets) {
        a.push_back("--offset");
        a.push_back(o);
    }
    return a;
}

// Each followed row's sf_<offset> equals, to the printed digits, the sf of the row of
// `eou clearance --reference FILE --offset OFF` for the same station and offset, and the
// minimum's offset MD and distance equal that row's offset_md and cc_distance. Rows are out
// before the next line is written; the followed rows equal a batch `eou run --offset`.
// `run_extra` are given to eou run, `clearance_extra` to eou clearance (the same rule options).
void expect_follow_equals_clearance(const std::vector<std::string> &run_extra,
                                    const std::vector<std::string> &clearance_extra,
                                    std::string &followed) {
    const Lines s = survey_lines(kClearanceRef);
    ASSERT_GT(s.data.size(), 90u);
    std::vector<std::string> args = {"run", "--follow", "--model", kClearanceModel, "--survey",
                                     "-"};
    const auto offs = offset_args();
    args.insert(args.end(), offs.begin(), offs.end());
    args.insert(args.end(), run_extra.begin(), run_extra.end());
    Eou e(args);
    ASSERT_TRUE(feed_line_by_line(e, s));
    e.close_stdin();
    const int code = e.finish();
    std::vector<std::string> cargs = {"clearance", "--reference", kClearanceRef, "--model",
                                      kClearanceModel};
    cargs.insert(cargs.end(), offs.begin(), offs.end());
    cargs.insert(cargs.end(), clearance_extra.begin(), clearance_extra.end());
    const auto cl = run_cli(cargs);
    ASSERT_TRUE(cl.exit_code == 0 || cl.exit_code == 1) << cl.err;
    EXPECT_EQ(code, cl.exit_code) << e.err; // exit 1 exactly when some SF < stop
    const Csv run = parse_csv(e.out), ref = parse_csv(cl.out);
    ASSERT_EQ(run.rows.size(), s.data.size());
    ASSERT_EQ(ref.rows.size(), 3 * s.data.size());
    const std::size_t r_md = run.col("md"), r_min = run.col("min_sf"),
                      r_min_off = run.col("min_sf_offset"), r_omd = run.col("min_sf_offset_md"),
                      r_dist = run.col("min_sf_distance"), r_status = run.col("clearance_status");
    const std::size_t c_off = ref.col("offset"), c_md = ref.col("ref_md"), c_sf = ref.col("sf"),
                      c_omd = ref.col("offset_md"), c_dist = ref.col("cc_distance"),
                      c_status = ref.col("status");
    std::size_t compared = 0, minima = 0;
    for (const auto &cr : ref.rows) {
        const std::string name = cr[c_off].substr(cr[c_off].rfind('/') + 1, 7); // "01-well"
        const std::size_t r_sf = run.col("sf_" + name);
        const auto it = std::find_if(run.rows.begin(), run.rows.end(),
                                     [&](const auto &rr) { return rr[r_md] == cr[c_md]; });
        ASSERT_NE(it, run.rows.end()) << "no followed row at MD " << cr[c_md];
        const auto &rr = *it;
        EXPECT_EQ(rr[r_sf], cr[c_sf]) << name << " at MD " << cr[c_md];
        ++compared;
        if (rr[r_min_off] == name) {
            EXPECT_EQ(rr[r_min], cr[c_sf]) << "MD " << cr[c_md];
            EXPECT_EQ(rr[r_omd], cr[c_omd]) << "MD " << cr[c_md];
            EXPECT_EQ(rr[r_dist], cr[c_dist]) << "MD " << cr[c_md];
            EXPECT_EQ(rr[r_status], cr[c_status]) << "MD " << cr[c_md];
            ++minima;
        }
    }
    EXPECT_EQ(compared, 3 * s.data.size());
    EXPECT_EQ(minima, s.data.size());
    std::vector<std::string> bargs = {"run", "--model", kClearanceModel, "--survey", kClearanceRef};
    bargs.insert(bargs.end(), offs.begin(), offs.end());
    bargs.insert(bargs.end(), run_extra.begin(), run_extra.end());
    const auto batch = run_cli(bargs);
    EXPECT_EQ(batch.exit_code, code) << batch.err;
    EXPECT_EQ(rows_of(e.out), rows_of(batch.out));
    followed = e.out;
}

TEST(FollowCli, OffsetSfEqualsClearanceRowsToThePrintedDigits) {
    std::string out;
    expect_follow_equals_clearance({}, {}, out);
    // The offsets and the rule named in the header.
    for (const char *h : {"# clearance rule: SF = (D - R_ref - R_off - S_m)",
                          "# clearance parameters: k 3.5, sigma_pa 0.5 m (1 sigma), S_m 0.3 m",
                          "# clearance sigma combination: independent wells",
                          "# offset 01-well: tests/data/clearance/surveys/01-well.csv, model ",
                          "# clearance policy: stop if SF < 1; caution if SF < 1.5;"})
        EXPECT_NE(out.find(h), std::string::npos) << h;
}

// The rule's options and the policy file are the ones of eou clearance: other k, sigma_pa,
// S_m, an offset diameter and a three-level policy give the clearance rows' SF and status.
TEST(FollowCli, OffsetRuleOptionsAndPolicyAreClearances) {
    const std::string pol = eou::test::temp_dir() + "/policy.txt";
    eou::test::write_file(pol, "critical: 0.75\nstop: 1.0\ncaution: 2.5\n");
    const std::vector<std::string> rule = {"--k",      "3",  "--sigma-pa",        "0.8",
                                           "--surface-margin", "0.5", "--offset-diameter",
                                           "12.25in"};
    std::vector<std::string> run_extra = rule, cl_extra = rule;
    run_extra.insert(run_extra.end(), {"--clearance-policy", pol});
    cl_extra.insert(cl_extra.end(), {"--policy", pol});
    std::string out;
    expect_follow_equals_clearance(run_extra, cl_extra, out);
    EXPECT_NE(out.find("# clearance parameters: k 3, sigma_pa 0.8 m (1 sigma), S_m 0.5 m"),
              std::string::npos);
    EXPECT_NE(out.find("hole radius 0.155575 m (--offset-diameter)"), std::string::npos) << out;
    EXPECT_NE(out.find(",critical\n"), std::string::npos) << "a station below 0.75";
}

// Alerts through a pipe: one per offset and level at the first station below it, on stderr
// and to --alert-exec, which is not waited for (its command blocks until the test lets it go,
// after the last row has come back). The clearance set's offset 03 goes below caution and stop,
// offset 01 below caution (docs/clearance.md §6).
TEST(FollowCli, OffsetAlertsOncePerLevelWithoutBlocking) {
    const std::string dir = eou::test::temp_dir();
    const Lines s = survey_lines(kClearanceRef);
    std::vector<std::string> args = {
        "run", "--follow", "--model", kClearanceModel, "--survey", "-", "--alert-exec",
        "while [ ! -f '" + dir + "/go' ]; do sleep 0.05; done; echo \"$EOU_ALERT_OFFSET "
        "$EOU_ALERT_LEVEL $EOU_ALERT_LINE $EOU_ALERT_SF\" >> '" + dir + "/alerts'"};
    const auto offs = offset_args();
    args.insert(args.end(), offs.begin(), offs.end());
    Eou e(args);
    ASSERT_TRUE(feed_line_by_line(e, s, " (blocked by --alert-exec?)"));
    // Every row came back while the alert commands were still waiting; now let them go (they
    // hold eou's stderr open, so finish() below waits for them).
    eou::test::write_file(dir + "/go", "");
    e.close_stdin();
    const int code = e.finish();
    // The expected alerts, from the rows: the first station of each offset below each level.
    const Csv run = parse_csv(e.out);
    const std::size_t r_md = run.col("md");
    std::vector<std::string> want;
    bool stop = false;
    for (const auto &path : kClearanceOffsets) {
        const std::string name = path.substr(path.rfind('/') + 1, 7);
        const std::size_t c = run.col("sf_" + name);
        for (const auto &[level, below] :
             std::vector<std::pair<std::string, double>>{{"caution", 1.5}, {"stop", 1.0}}) {
            for (std::size_t k = 0; k < run.rows.size(); ++k) {
                if (!(std::stod(run.rows[k][c]) < below))
                    continue;
                // Line of the station: the header lines of the survey, then one per station.
                const std::size_t head_lines =
                    static_cast<std::size_t>(std::count(s.head.begin(), s.head.end(), '\n'));
                want.push_back(path + " " + level + " " + std::to_string(head_lines + k + 1));
                const std::string msg = "MD " + run.rows[k][r_md] + " m: SF ";
                const std::string tail =
                    " against offset " + name + " (" + path + ", closest at MD ";
                const std::size_t at = e.err.find(msg);
                EXPECT_NE(at, std::string::npos) << msg << "\n" << e.err;
                EXPECT_NE(e.err.find(tail), std::string::npos) << e.err;
                EXPECT_NE(e.err.find(") is below " + level + " (SF < "), std::string::npos);
                stop = stop || level == "stop";
                break;
            }
        }
    }
    ASSERT_FALSE(want.empty()) << "the test needs an offset below caution";
    EXPECT_EQ(code, stop ? 1 : 0) << e.err;
    std::string alerts;
    for (int i = 0; i < kHangGuardMs / 10; ++i) {
        std::ifstream f(dir + "/alerts");
        std::stringstream ss;
        ss << f.rdbuf();
        alerts = ss.str();
        if (std::count(alerts.begin(), alerts.end(), '\n') == static_cast<long>(want.size()))
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_EQ(static_cast<std::size_t>(std::count(alerts.begin(), alerts.end(), '\n')),
              want.size())
        << alerts;
    for (const auto &w : want)
        EXPECT_NE(alerts.find(w + " "), std::string::npos) << w << " in\n" << alerts;
    const std::size_t alert_lines = [&] {
        std::size_t n = 0;
        for (std::size_t at = 0; (at = e.err.find("eou: alert: <stdin>:", at)) != std::string::npos;
             ++at)
            ++n;
        return n;
    }();
    EXPECT_EQ(alert_lines, want.size()) << e.err;
}

// An offset that does not load: exit 2 before any row, the file named.
TEST(FollowCli, OffsetThatFailsToLoadStopsBeforeAnyRow) {
    const Lines s = survey_lines(kClearanceRef);
    const std::string dir = eou::test::temp_dir();
    eou::test::write_file(dir + "/bad.csv", "# slot_north_m: 0\n# slot_east_m: 5\n"
                                            "# hole_diameter: 8.5in\nmd,inc,azi\n0,0,0\n10,x,0\n");
    Eou e({"run", "--follow", "--model", kClearanceModel, "--survey", "-", "--offset",
           kClearanceOffsets[0], "--offset", dir + "/bad.csv"});
    e.write(s.head);
    e.write(s.data[0]);
    e.close_stdin();
    EXPECT_EQ(e.finish(), 2);
    EXPECT_EQ(e.out, "");
    EXPECT_NE(e.err.find(dir + "/bad.csv:6:"), std::string::npos) << e.err;
}

} // namespace
