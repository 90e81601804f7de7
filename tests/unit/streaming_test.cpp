// Streaming (scale): the chunked reader, well preparation and propagator must give
// exactly the same numbers as the whole-survey path, for every chunk size, including chunks
// of one station (the propagator then holds each station back until its successor arrives).
// Exact equality is intended: both paths run the same arithmetic in the same order.
#include "cli/memory_limit.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/iscwsa_json.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/propagate.hpp"
#include "eou/units.hpp"
#include "eou/well.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using namespace eou;
using eou::test::source_path;

struct Case {
    const char* model;
    const char* survey;
    bool time_stamps; // add synthetic time_s (60 s per station) to exercise the stamp clock
};

WellParameters params() {
    WellParameters p;
    p.latitude = 52 * units::kDeg;
    p.gravity = 9.80665;
    p.btotal = 50000;
    p.dip = 72 * units::kDeg;
    p.declination = 4 * units::kDeg;
    p.convergence = 1 * units::kDeg;
    return p;
}

std::string survey_text(const Case& c) {
    std::ifstream in(source_path(c.survey));
    std::stringstream ss;
    ss << in.rdbuf();
    if (!c.time_stamps) return ss.str();
    // Append a time_s column: header gets ",time_s", row k gets "," + 60k.
    std::istringstream lines(ss.str());
    std::string line, out;
    bool header = false;
    int row = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#') {
            out += line + '\n';
            continue;
        }
        if (!header) {
            header = true;
            out += line + ",time_s\n";
            continue;
        }
        out += line + "," + std::to_string(60 * row++) + '\n';
    }
    return out;
}

struct Whole {
    Survey survey;
    PreparedWell well;
    PropagationResult result;
};

Whole whole(const ToolModel& m, const std::string& text, const PropagationOptions& o) {
    std::istringstream in(text);
    Whole w;
    w.survey = io::read_survey_csv(in, "s.csv").survey;
    w.well = prepare_well(m, w.survey, params(), PositionMethod::MinimumCurvature);
    w.result = propagate(m, w.well.geometry, w.well.params, o);
    return w;
}

class Streaming : public ::testing::TestWithParam<Case> {};

TEST_P(Streaming, ChunkedEqualsWholeBitForBit) {
    const Case c = GetParam();
    const ToolModel m = io::load_ipm_yaml_file(source_path(c.model));
    PropagationOptions o;
    o.per_term = true;
    o.block_size = 5; // blocks straddle chunk boundaries
    if (std::string(c.model).find("gyro-ns-ct") != std::string::npos && !c.time_stamps)
        o.time.running_speed = 1000.0;
    const std::string text = survey_text(c);
    const Whole ref = whole(m, text, o);
    const std::size_t n = ref.survey.size();
    ASSERT_GT(n, 100u);

    for (std::size_t chunk : {1u, 2u, 3u, 7u, 64u, 100000u}) {
        SCOPED_TRACE("chunk " + std::to_string(chunk));
        std::istringstream in(text);
        io::SurveyCsvReader reader(in, "s.csv");
        WellPreparer prep(m, reader.header(), params(), PositionMethod::MinimumCurvature);
        std::optional<Propagator> prop;
        Survey part;
        WellGeometry g;
        Positions pos;
        std::size_t read = 0, produced = 0;
        auto drain = [&] {
            Propagator::Block b;
            while (prop->next(b)) {
                ASSERT_EQ(b.first, produced);
                for (std::size_t j = 0; j < b.count; ++j) {
                    const std::size_t k = b.first + j;
                    const Cov6 t = ref.result.total.at(k);
                    const double want[6] = {t.nn, t.ee, t.vv, t.ne, t.nv, t.ev};
                    for (int comp = 0; comp < 6; ++comp) {
                        ASSERT_EQ(b.total[comp][j], want[comp]) << "station " << k;
                        for (std::size_t term = 0; term < b.per_term.size(); ++term) {
                            const Cov6 pt = ref.result.per_term[term].at(k);
                            const double pw[6] = {pt.nn, pt.ee, pt.vv, pt.ne, pt.nv, pt.ev};
                            ASSERT_EQ(b.per_term[term][comp][j], pw[comp])
                                << "station " << k << " term " << term;
                        }
                    }
                }
                produced += b.count;
            }
        };
        while (true) {
            part = Survey{};
            const std::size_t got = reader.read(part, chunk);
            if (got > 0) {
                prep.add(part, g, pos);
                for (std::size_t j = 0; j < got; ++j) {
                    const std::size_t k = read + j;
                    ASSERT_EQ(part.md[j], ref.survey.md[k]);
                    ASSERT_EQ(part.line[j], ref.survey.line[k]);
                    ASSERT_EQ(g.azi[j], ref.well.geometry.azi[k]);
                    ASSERT_EQ(g.tvd[j], ref.well.geometry.tvd[k]);
                    ASSERT_EQ(pos.north[j], ref.well.positions.north[k]);
                    ASSERT_EQ(pos.east[j], ref.well.positions.east[k]);
                    ASSERT_EQ(pos.tvd[j], ref.well.positions.tvd[k]);
                }
                read += got;
                if (!prop) prop.emplace(m, g, prep.params(), o, Propagator::Streaming{});
                else prop->push(g);
            }
            if (reader.done()) break;
            drain();
            // Held back: at most the last station read.
            EXPECT_GE(produced + 1, read);
        }
        prop->finish();
        drain();
        EXPECT_EQ(read, n);
        EXPECT_EQ(produced, n);
        EXPECT_EQ(prep.finish_warnings(), [&] {
            std::vector<std::string> w;
            for (const auto& s : ref.well.warnings)
                if (s.find("tie-on") == std::string::npos) w.push_back(s);
            return w;
        }());
        EXPECT_EQ(prop->warnings(), ref.result.warnings);
    }
}

// Following a survey (eou run --follow): each station's row is wanted when the station arrives,
// before its successor. Propagator::next_newest() must give exactly the whole-well numbers
// (docs/error-model.md §2.5: C_K needs stations <= K), and next() must not give it again.
// Also with the exact random-walk propagation of docs/error-model.md §4.8 and with formula
// weightings.
TEST_P(Streaming, NewestStationOnArrivalEqualsWholeBitForBit) {
    const Case c = GetParam();
    // Variant 0: the model as shipped; 1: exact random walk (§4.8); 2: every weighting that
    // has a formula equivalent evaluated as a formula (the ISCWSA JSON path, Kind::Formula).
    for (int variant : {0, 1, 2}) {
        SCOPED_TRACE("variant " + std::to_string(variant));
        ToolModel m = io::load_ipm_yaml_file(source_path(c.model));
        if (variant == 1) m.parameters.gyro.random_walk_propagation = RandomWalkPropagation::Exact;
        if (variant == 2)
            for (ErrorTerm& t : m.terms)
                if (auto spec = io::builtin_formula(t.weighting)) {
                    t.weighting = Weighting::Formula;
                    t.formula = *spec;
                }
        PropagationOptions o;
        o.per_term = true;
        if (std::string(c.model).find("gyro-ns-ct") != std::string::npos && !c.time_stamps)
            o.time.running_speed = 1000.0;
        const std::string text = survey_text(c);
        const Whole ref = whole(m, text, o);
        const std::size_t n = ref.survey.size();
        std::istringstream in(text);
        io::SurveyCsvReader reader(in, "s.csv");
        WellPreparer prep(m, reader.header(), params(), PositionMethod::MinimumCurvature);
        std::optional<Propagator> prop;
        Survey part;
        WellGeometry g;
        Positions pos;
        std::size_t read = 0, produced = 0;
        auto check = [&](const Propagator::Block& b) {
            ASSERT_EQ(b.first, produced);
            for (std::size_t j = 0; j < b.count; ++j) {
                const std::size_t k = b.first + j;
                const Cov6 t = ref.result.total.at(k);
                const double want[6] = {t.nn, t.ee, t.vv, t.ne, t.nv, t.ev};
                for (int comp = 0; comp < 6; ++comp) {
                    ASSERT_EQ(b.total[comp][j], want[comp]) << "station " << k;
                    for (std::size_t term = 0; term < b.per_term.size(); ++term) {
                        const Cov6 pt = ref.result.per_term[term].at(k);
                        const double pw[6] = {pt.nn, pt.ee, pt.vv, pt.ne, pt.nv, pt.ev};
                        ASSERT_EQ(b.per_term[term][comp][j], pw[comp])
                            << "station " << k << " term " << term;
                    }
                }
            }
            produced += b.count;
        };
        Propagator::Block b;
        while (true) {
            part = Survey{};
            const std::size_t got = reader.read(part, 1);
            if (got > 0) {
                prep.add(part, g, pos);
                read += got;
                if (!prop) prop.emplace(m, g, prep.params(), o, Propagator::Streaming{});
                else prop->push(g);
                EXPECT_FALSE(prop->next(b)) << "next() gives nothing held back";
                ASSERT_TRUE(prop->next_newest(b)) << "station " << read - 1;
                ASSERT_EQ(b.count, 1u);
                check(b);
                if (::testing::Test::HasFatalFailure()) return;
                EXPECT_FALSE(prop->next_newest(b)) << "the newest station is given once";
                EXPECT_EQ(produced, read);
            }
            if (reader.done()) break;
        }
        prop->finish();
        EXPECT_FALSE(prop->next(b)) << "nothing is given twice";
        EXPECT_EQ(produced, n);
        EXPECT_EQ(prop->warnings(), ref.result.warnings);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Models, Streaming,
    ::testing::Values(Case{"models/iscwsa-mwd-rev5.yaml", "surveys/iscwsa-1.csv", false},
                      Case{"models/iscwsa-mwd-rev4.yaml", "surveys/iscwsa-2.csv", false},
                      Case{"models/owsg-gyro-ns-ct.yaml", "surveys/iscwsa-1.csv", false},
                      Case{"models/owsg-gyro-ns-ct.yaml", "surveys/iscwsa-2.csv", true},
                      Case{"models/owsg-gyro-mwd.yaml", "surveys/iscwsa-1.csv", false}),
    [](const auto& info) {
        std::string s = std::string(info.param.model).substr(7) + "_" +
                        std::string(info.param.survey).substr(8) +
                        (info.param.time_stamps ? "_stamps" : "");
        for (char& ch : s)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        return s;
    });

TEST(StreamingReader, ErrorsAfterManyGoodRowsAreAllReported) {
    std::string text = "md,inc,azi\n";
    for (int k = 0; k < 1000; ++k) text += std::to_string(k) + ",1,2\n";
    text += "999,1,2\n";       // line 1002: MD not increasing
    text += "1001,x,2\n";      // line 1003: not a number
    for (int k = 1002; k < 1100; ++k) text += std::to_string(k) + ",1,2\n";
    std::istringstream in(text);
    io::SurveyCsvReader reader(in, "big.csv");
    Survey part;
    EXPECT_EQ(reader.read(part, 600), 600u);
    part = Survey{};
    try {
        reader.read(part, 600);
        FAIL() << "expected InputErrors";
    } catch (const InputErrors& e) {
        ASSERT_EQ(e.errors().size(), 2u);
        EXPECT_EQ(e.errors()[0].where().line, 1002);
        EXPECT_EQ(e.errors()[1].where().line, 1003);
        EXPECT_EQ(e.errors()[1].where().column, 6);
    }
}

} // namespace

namespace {

// A survey longer than one streaming chunk (65536 stations) whose last row is bad: the rows
// before it have been written to the temporary output by then; the error must still leave no
// file behind and name the line.
TEST(StreamingCli, ErrorAfterFirstChunkLeavesNoFile) {
    const std::string dir = eou::test::temp_dir();
    std::string text = "# latitude_deg: 60\n# btotal_nT: 50000\n# dip_deg: 72\n# declination_deg: 0\nmd,inc,azi\n";
    const int n = 70000;
    text.reserve(static_cast<std::size_t>(n) * 16);
    for (int k = 0; k < n; ++k) text += std::to_string(k) + ",2,30\n";
    const std::string good = dir + "/good.csv", bad = dir + "/bad.csv", out = dir + "/out.csv";
    eou::test::write_file(good, text);
    eou::test::write_file(bad, text + "70000,2,abc\n");

    auto r = eou::test::run_cli({"run", "-m", "models/iscwsa-mwd-rev4.yaml", "-s", bad, "-o", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(bad + ":70006:9: column 'azi': cannot parse \"abc\" as a number"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(std::ifstream(out).good()) << "partial output left behind";

    r = eou::test::run_cli({"run", "-m", "models/iscwsa-mwd-rev4.yaml", "-s", good, "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto table = eou::test::read_csv(out);
    EXPECT_EQ(table.rows.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(table.rows.back()[0], "69999");
    const std::string head = eou::test::read_file(out).substr(0, 400);
    EXPECT_NE(head.find("(more than 65536 stations, streamed, depths read in m)"), std::string::npos)
        << head;
    // The same survey through stdin gives the same bytes.
    const auto piped = eou::test::run_cli({"run", "-m", "models/iscwsa-mwd-rev4.yaml", "-s", "-"},
                                          eou::test::read_file(good));
    ASSERT_EQ(piped.exit_code, 0) << piped.err;
    std::string from_file = eou::test::read_file(out);
    const auto at = from_file.find(good);
    ASSERT_NE(at, std::string::npos);
    from_file.replace(at, good.size(), "<stdin>");
    EXPECT_EQ(piped.out, from_file);
    std::filesystem::remove_all(dir);
}

} // namespace

namespace {

// Bounded memory, shown with the CLI's own address-space limit (EOU_MEMORY_LIMIT): 1 M
// stations would need ~90 MB held in memory (a 3 M-station survey makes 'eou compare', which
// holds its surveys, fail under this limit, memory_limit_test.cpp); streamed, 'eou run'
// finishes under 64 MB.
TEST(StreamingCli, MillionStationsRunUnderA64MegabyteLimit) {
    if (eou::cli::kAddressSanitizer) GTEST_SKIP() << "no memory limit under AddressSanitizer";
    const std::string dir = eou::test::temp_dir();
    const std::string survey =
        eou::test::write_straight_survey(dir + "/big.csv", 1'000'000, 1, "12.5,45");
    const std::string cmd = "cd " + std::string(EOU_SOURCE_DIR) + " && EOU_MEMORY_LIMIT=64M " +
                            EOU_BINARY + " run -m models/iscwsa-mwd-rev4.yaml -s " + survey +
                            " --latitude 50 --btotal 50000 --dip 70 --declination 0 2> " + dir +
                            "/err | tail -n 1 > " + dir + "/last";
    const int status = std::system(("bash -o pipefail -c '" + cmd + "'").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 0) << eou::test::read_file(dir + "/err");
    EXPECT_EQ(eou::test::read_file(dir + "/last").rfind("999999,12.5,45,", 0), 0u)
        << eou::test::read_file(dir + "/last");
    std::filesystem::remove_all(dir);
}

} // namespace

namespace {

// eou compare and eou report run their wells chunk by chunk over the survey in memory and keep
// running maxima, the TD rows and the reduced plot series, not the rows: on 1 M stations both
// finish under an 80 MB address-space limit (they needed ~105 MB and ~800 MB resident when they
// held the rows), about 30 B per station above the fixed baseline for the survey's own arrays.
// The report's CSV of every station is streamed beside it, whole.
TEST(StreamingCli, MillionStationsCompareAndReportUnderAnEightyMegabyteLimit) {
    if (eou::cli::kAddressSanitizer) GTEST_SKIP() << "no memory limit under AddressSanitizer";
    const std::string dir = eou::test::temp_dir();
    const int n = 1'000'000;
    const std::string survey = eou::test::write_straight_survey(
        dir + "/big.csv", n, 1, "12.5,45",
        "# latitude_deg: 50\n# btotal_nT: 50000\n# dip_deg: 70\n# declination_deg: 0\n");
    const std::string run = "cd " + std::string(EOU_SOURCE_DIR) + " && EOU_MEMORY_LIMIT=80M " +
                            EOU_BINARY + " ";
    int status = std::system((run + "compare -m models/iscwsa-mwd-rev4.yaml -s " + survey +
                              " -t h=1:10 -j 1 -o " + dir + "/compare.csv 2> " + dir + "/err")
                                 .c_str());
    // 0 or 1 (the tolerance's verdict); 2 is the out-of-memory error.
    EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1)
        << WEXITSTATUS(status) << ": " << eou::test::read_file(dir + "/err");
    const auto rows = eou::test::read_csv(dir + "/compare.csv");
    ASSERT_EQ(rows.rows.size(), 1u);
    EXPECT_EQ(rows.rows[0][2], "999999") << "td";
    EXPECT_EQ(rows.rows[0][10], WEXITSTATUS(status) == 0 ? "PASS" : "FAIL");
    status = std::system((run + "report -m models/iscwsa-mwd-rev4.yaml -s " + survey +
                          " -t h=1:10 --date D -o " + dir + "/r.html 2> " + dir + "/err")
                             .c_str());
    EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1)
        << WEXITSTATUS(status) << ": " << eou::test::read_file(dir + "/err");
    const std::string html = eou::test::read_file(dir + "/r.html");
    EXPECT_NE(html.find("<td>999999.00</td>"), std::string::npos) << "TD row in the table";
    EXPECT_NE(html.find("one station in 501 of 1000000, and TD"), std::string::npos);
    std::ifstream csv(dir + "/r-stations-1.csv");
    std::string line, last;
    std::size_t lines = 0;
    while (std::getline(csv, line)) {
        ++lines;
        last = line;
    }
    EXPECT_EQ(lines, static_cast<std::size_t>(n) + 4) << "every station, three comments, header";
    EXPECT_EQ(last.rfind("999999,12.5,45,", 0), 0u) << last;
    std::filesystem::remove_all(dir);
}

} // namespace

namespace {

// eou overlap holds the surveys of its columns and one p_below per common depth, not the
// columns (positions, covariances, G-term vectors) or the rows: each pair runs both columns
// block by block, once to judge it and once to write its rows. Two columns of 300,000 stations
// finish under an 80 MB limit (about 45 MB resident; they needed ~350 MB when the columns, rows
// and the whole table of cells were held, and failed under 96 MB), every row written.
TEST(StreamingCli, OverlapOfTwo300kStationColumnsUnderAnEightyMegabyteLimit) {
    if (eou::cli::kAddressSanitizer) GTEST_SKIP() << "no memory limit under AddressSanitizer";
    const std::string dir = eou::test::temp_dir();
    const int n = 300'000;
    const std::string survey = eou::test::write_straight_survey(
        dir + "/col.csv", n, 10, "0.5,45",
        "# latitude_deg: 60\n# btotal_nT: 50000\n# dip_deg: 72\n# declination_deg: -4\n");
    const std::string cmd = "cd " + std::string(EOU_SOURCE_DIR) + " && EOU_MEMORY_LIMIT=80M " +
                            EOU_BINARY + " overlap -m models/iscwsa-mwd-rev5.yaml -s " +
                            survey + " -s " + survey + " --spacing 0.5m --diameter 0.88m "
                            "--min-overlap 0.1m -o " + dir + "/overlap.csv 2> " + dir + "/err";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1)
        << WEXITSTATUS(status) << ": " << eou::test::read_file(dir + "/err");
    const auto table = eou::test::read_csv(dir + "/overlap.csv");
    ASSERT_EQ(table.rows.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(table.rows.back()[0], "1-2");
    EXPECT_EQ(table.rows.back()[1], "2999990");
    std::filesystem::remove_all(dir);
}

} // namespace

namespace {

// eou survey streams too: 1 M raw readings held in memory would need ~100 MB for the readings
// alone (and several times that for the rows); read and written one station at a time, the
// conversion and the pipe into eou run both finish under 64 MB each.
TEST(StreamingCli, MillionRawReadingsSurveyPipedIntoRunUnderA64MegabyteLimit) {
    if (eou::cli::kAddressSanitizer) GTEST_SKIP() << "no memory limit under AddressSanitizer";
    const std::string dir = eou::test::temp_dir();
    std::string text = "md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT\n";
    const int n = 1'000'000;
    text.reserve(static_cast<std::size_t>(n) * 40);
    // Inclination atan2(sqrt(0.2^2 + 0.1^2), 0.97) = 12.98 deg at every station.
    for (int k = 0; k < n; ++k) text += std::to_string(k) + ",0.2,0.1,0.97,20000,5000,45000\n";
    const std::string log = dir + "/big.csv";
    eou::test::write_file(log, text);
    text = std::string();
    const std::string limit = "EOU_MEMORY_LIMIT=64M ";
    const std::string cmd = "cd " + std::string(EOU_SOURCE_DIR) + " && " + limit + EOU_BINARY +
                            " survey " + log + " --declination 0 2> " + dir + "/err1 | " + limit +
                            EOU_BINARY + " run -m models/iscwsa-mwd-rev4.yaml -s - --latitude 50 "
                            "--btotal 50000 --dip 70 --declination 0 2> " + dir +
                            "/err2 | tail -n 1 > " + dir + "/last";
    const int status = std::system(("bash -o pipefail -c '" + cmd + "'").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 0) << eou::test::read_file(dir + "/err1")
                                      << eou::test::read_file(dir + "/err2");
    EXPECT_EQ(eou::test::read_file(dir + "/last").rfind("999999,12.98119", 0), 0u)
        << eou::test::read_file(dir + "/last");
    std::filesystem::remove_all(dir);
}

} // namespace

namespace {

// eou run computes the next block on one thread while another writes the last block's rows
// (--jobs, docs/cli.md "eou run"): 200,001 stations are four reading chunks and 782 blocks of
// 256, formatted in pieces on both threads, and every output, warning
// and error must be the same as on one thread, byte for byte.
struct RunOutput {
    int exit_code;
    std::string out, err, file;
};

RunOutput run_jobs(std::vector<std::string> args, const std::string& jobs, const std::string& out) {
    args.insert(args.end(), {"--jobs", jobs});
    if (!out.empty()) {
        std::filesystem::remove(out);
        args.insert(args.end(), {"-o", out});
    }
    const auto r = eou::test::run_cli(args);
    const bool has_file = !out.empty() && std::ifstream(out).good();
    return {r.exit_code, r.out, r.err, has_file ? eou::test::read_file(out) : std::string("<none>")};
}

void expect_same_on_two_threads(const std::vector<std::string>& args, const std::string& out) {
    const RunOutput one = run_jobs(args, "1", out), two = run_jobs(args, "2", out);
    std::string what;
    for (const auto& a : args) what += a + " ";
    EXPECT_EQ(one.exit_code, two.exit_code) << what << one.err << two.err;
    EXPECT_EQ(one.err, two.err) << what;
    EXPECT_TRUE(one.out == two.out) << what << "stdout differs";
    EXPECT_TRUE(one.file == two.file) << what << "output file differs";
}

TEST(StreamingCli, TwoThreadsWriteTheSameBytesAsOne) {
    const std::string dir = eou::test::temp_dir();
    const int n = 200'001;
    std::string text = "md,inc,azi\n";
    text.reserve(static_cast<std::size_t>(n) * 24);
    // A build-up and turn, so that the numbers vary in every column.
    for (int k = 0; k < n; ++k)
        text += std::to_string(10 * k) + "," + std::to_string(k == 0 ? 0.0 : 5 + 80.0 * k / n) +
                "," + std::to_string(30 + 0.001 * k) + "\n";
    const std::string survey = dir + "/s.csv", out = dir + "/out.csv";
    eou::test::write_file(survey, text);
    const std::vector<std::string> base = {"run", "-m", "models/iscwsa-mwd-rev5.yaml",
                                           "-s", survey, "--latitude", "50", "--btotal",
                                           "50000", "--dip", "70", "--declination", "0"};
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> a = base;
        a.insert(a.end(), extra.begin(), extra.end());
        return a;
    };
    const RunOutput one = run_jobs(base, "1", out);
    ASSERT_EQ(one.exit_code, 0) << one.err;
    ASSERT_EQ(eou::test::read_csv(out).rows.size(), static_cast<std::size_t>(n));
    expect_same_on_two_threads(base, out);
    expect_same_on_two_threads(base, "");                                 // stdout
    expect_same_on_two_threads(with({"--format", "json", "--stations", "every:7"}), out);
    expect_same_on_two_threads(with({"--format", "md", "--columns", "md,n,e,sigma"}), out);
    expect_same_on_two_threads(with({"--stations", "md:1000,1999990,2000000"}), out);

    // Stations outside the model's validity (inc_max 89 deg) in the third block: flagged with
    // a warning at the end, or with --strict an error naming the line and no file.
    std::string steep = "md,inc,azi\n";
    steep.reserve(text.size());
    for (int k = 0; k < n; ++k)
        steep += std::to_string(10 * k) + "," + (k == 0 ? "0" : k >= 150'000 ? "95" : "60") +
                 ",30\n";
    const std::string steep_survey = dir + "/steep.csv";
    eou::test::write_file(steep_survey, steep);
    std::vector<std::string> gyro = base;
    gyro[2] = "models/owsg-gyro-mwd.yaml";
    gyro[4] = steep_survey;
    gyro.insert(gyro.end(), {"--gravity", "9.81"});
    const RunOutput flagged = run_jobs(gyro, "2", out);
    EXPECT_EQ(flagged.exit_code, 0) << flagged.err;
    EXPECT_NE(flagged.err.find("warning"), std::string::npos) << flagged.err;
    expect_same_on_two_threads(gyro, out);
    gyro.push_back("--strict");
    const RunOutput strict = run_jobs(gyro, "2", out);
    EXPECT_EQ(strict.exit_code, 2) << strict.err;
    EXPECT_NE(strict.err.find(steep_survey + ":150002"), std::string::npos) << strict.err;
    EXPECT_EQ(strict.file, "<none>");
    expect_same_on_two_threads(gyro, out);

    // --per-term (one row per station and term, formatted in pieces too, from the block's own
    // copy of the per-term covariances) and a three-leg program's leg column: 5,001 stations.
    std::string short_text;
    for (std::size_t pos = 0, lines = 0; lines < 5002; ++lines) {
        const std::size_t end = text.find('\n', pos) + 1;
        short_text.append(text, pos, end - pos);
        pos = end;
    }
    const std::string short_survey = dir + "/short.csv";
    eou::test::write_file(short_survey, short_text);
    std::vector<std::string> short_base = base;
    short_base[4] = short_survey;
    std::vector<std::string> per_term = short_base;
    per_term.push_back("--per-term");
    expect_same_on_two_threads(per_term, out);
    std::vector<std::string> legs = {"run", "--leg", "models/iscwsa-mwd-rev5.yaml:15000",
                                     "--leg", "models/iscwsa-mwd-rev4.yaml:30000", "--leg",
                                     "models/iscwsa-mwd-rev5.yaml:end"};
    legs.insert(legs.end(), short_base.begin() + 3, short_base.end());
    expect_same_on_two_threads(legs, out);
    legs.push_back("--per-term");
    expect_same_on_two_threads(legs, out);

    // A bad line in the last block: exit 2, the line named, no file, on both paths.
    eou::test::write_file(survey, text + "2000010,2,abc\n");
    const RunOutput bad = run_jobs(base, "2", out);
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
    EXPECT_NE(bad.err.find(survey + ":200003:11: column 'azi'"), std::string::npos) << bad.err;
    EXPECT_EQ(bad.file, "<none>");
    expect_same_on_two_threads(base, out);
    std::filesystem::remove_all(dir);
}

} // namespace
