// The shared CSV tokenizer (src/eou/io/csv_tokenizer.hpp): line splitting across buffer
// boundaries against std::getline, the line cap, quoting, columns and number parsing against
// std::from_chars.
#include "eou/io/csv_tokenizer.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <memory>
#include <random>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace {

using eou::io::CsvField;
using eou::io::LineReader;

std::vector<std::string> lines_of(const std::string &text, std::size_t cap = eou::io::kMaxLineBytes) {
    std::istringstream in(text);
    LineReader r(in, "t.csv", cap);
    std::vector<std::string> out;
    std::string_view line;
    while (r.next(line)) {
        out.emplace_back(line);
        EXPECT_EQ(r.line_number(), static_cast<std::int64_t>(out.size()));
    }
    return out;
}

TEST(CsvTokenizer, LinesMatchGetlineAcrossBufferBoundaries) {
    // ~5 MB of lines of 0..3000 bytes: many lines straddle the 1 MiB reads.
    std::string text;
    std::uint64_t s = 12345;
    for (int i = 0; text.size() < 5'000'000; ++i) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const std::size_t len = (s >> 33) % 3000;
        text.append(len, static_cast<char>('a' + i % 26));
        text += (i % 5 == 0) ? "\r\n" : "\n";
    }
    text += "last line without a newline";
    std::vector<std::string> expect;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
        if (!l.empty() && l.back() == '\r')
            l.pop_back();
        expect.push_back(l);
    }
    EXPECT_EQ(lines_of(text), expect);
}

TEST(CsvTokenizer, BomAndCarriageReturnDropped) {
    EXPECT_EQ(lines_of("\xEF\xBB\xBFmd,inc\r\n1,2\r\n\n3"),
              (std::vector<std::string>{"md,inc", "1,2", "", "3"}));
    EXPECT_EQ(lines_of("a\n\xEF\xBB\xBF"), (std::vector<std::string>{"a", "\xEF\xBB\xBF"}));
    EXPECT_TRUE(lines_of("").empty());
}

TEST(CsvTokenizer, LineLongerThanTheCapIsAnErrorWithItsLine) {
    EXPECT_EQ(lines_of(std::string(100, 'x') + "\n", 100).size(), 1u);
    EXPECT_EQ(lines_of(std::string(100, 'x') + "\r\n", 100).size(), 1u);
    try {
        lines_of("ok\n" + std::string(101, 'x') + "\nmore\n", 100);
        FAIL() << "no error";
    } catch (const eou::InputError &e) {
        EXPECT_STREQ(e.what(), "t.csv:2:1: line is longer than 100 bytes; expected a text file "
                               "with one record per line");
    }
    try { // no newline at all: stops after the cap, does not buffer the stream whole
        lines_of("ok\n" + std::string(5000, 'x'), 100);
        FAIL() << "no error";
    } catch (const eou::InputError &e) {
        EXPECT_EQ(e.where().line, 2);
    }
}

TEST(CsvTokenizer, DevZeroStopsAtTheCap) {
    auto r = LineReader::open("/dev/zero", "cannot open", 4u << 20);
    std::string_view line;
    EXPECT_THROW(r->next(line), eou::InputError);
    EXPECT_LE(r->bytes_read(), (4u << 20) + (2u << 20));
}

TEST(CsvTokenizer, OpenErrorNamesTheFile) {
    try {
        LineReader::open("/nonexistent/x.csv", "cannot open survey file");
        FAIL();
    } catch (const eou::InputError &e) {
        EXPECT_STREQ(e.what(), "/nonexistent/x.csv: cannot open survey file");
    }
}

TEST(CsvTokenizer, FieldsQuotesAndColumns) {
    std::vector<CsvField> f;
    eou::io::split_fields("a, \"b,c\" ,,d", ',', f);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0].text, "a");
    EXPECT_EQ(f[0].column, 1);
    EXPECT_EQ(f[1].text, " \"b,c\" ");
    EXPECT_EQ(f[1].column, 3);
    EXPECT_EQ(f[2].text, "");
    EXPECT_EQ(f[2].column, 11);
    EXPECT_EQ(f[3].column, 12);
    const CsvField u = eou::io::unquote(f[1]);
    EXPECT_EQ(u.text, "b,c");
    EXPECT_EQ(u.column, 5);
    EXPECT_EQ(eou::io::field_text(" \"1\"2 "), "12");
    eou::io::split_fields("x", ',', f);
    EXPECT_EQ(f.size(), 1u);
    eou::io::split_fields("", ',', f);
    EXPECT_EQ(f.size(), 1u);
    EXPECT_EQ(eou::io::detect_delimiter("a;b"), ';');
    EXPECT_EQ(eou::io::detect_delimiter("a\tb"), '\t');
    EXPECT_EQ(eou::io::detect_delimiter("a;b,c"), ',');
    EXPECT_EQ(eou::io::detect_delimiter("ab"), ',');
}

TEST(CsvTokenizer, NumbersAcceptedExactlyAsFromChars) {
    const char *cases[] = {"0",       "-0",     "1",      "+1",     "1.5",      "-2.25e-3",
                           "1e400",   "-1e400", "1e-400", "1e-310", "4.9e-324", "2.5e-324",
                           "nan",     "inf",    "-inf",   "Infinity", "1e",     "1.",
                           ".5",      "5.",     "0x10",   " 1",     "1 ",       "",
                           "+",       "++1",    "-",      "1,5",    "1d5",      "9.9999999995",
                           "0.000000000000000000000000000000000000001", "123456789012345678901234567890"};
    for (const char *c : cases) {
        std::string_view s = c;
        std::string_view t = s;
        if (!t.empty() && t.front() == '+')
            t.remove_prefix(1);
        double want = 0;
        const auto r = std::from_chars(t.data(), t.data() + t.size(), want);
        const bool ok = !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
        double got = -7;
        EXPECT_EQ(eou::io::parse_number(s, got), ok) << c;
        if (ok && !std::isnan(want)) {
            EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0) << c;
        }
    }
}

// The plain-decimal fast path of parse_number_prefix (what loggers write: sign, digits, point,
// digits) against std::from_chars bit for bit: random decimals of 1-20 digits with the point
// anywhere, values around 2^53 (where the exact division stops being allowed) and zeros, each
// read as a whole field and as the prefix of a field.
TEST(CsvTokenizer, PlainDecimalsBitForBitAsFromChars) {
    std::mt19937_64 gen(5);
    std::vector<std::string> cases = {"9007199254740992", "9007199254740993", "9007199254740991",
                                      "900719925474099.3", "0.9007199254740993", "-0",
                                      "-0.000", "00000000000000000001", "1234567890123456789",
                                      "12345678901234567890", "0.1", "-0.3", "123456.7890123"};
    for (int i = 0; i < 200000; ++i) {
        const int digits = 1 + static_cast<int>(gen() % 20);
        std::string t = gen() % 2 ? "-" : "";
        const int point = static_cast<int>(gen() % static_cast<unsigned>(digits + 1));
        for (int d = 0; d < digits; ++d) {
            if (d == point && d > 0)
                t += '.';
            t += static_cast<char>('0' + gen() % 10);
        }
        cases.push_back(t);
    }
    for (const std::string &c : cases) {
        double want = 0;
        const auto r = std::from_chars(c.data(), c.data() + c.size(), want);
        ASSERT_EQ(r.ec, std::errc()) << c;
        double got = -7, whole = -7;
        const std::string field = c + ",1";
        const char *end = eou::io::parse_number_prefix(field.data(), field.data() + field.size(), got);
        ASSERT_EQ(end, field.data() + c.size()) << c;
        ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << c;
        ASSERT_TRUE(eou::io::parse_number(c, whole)) << c;
        ASSERT_EQ(std::memcmp(&whole, &want, sizeof whole), 0) << c;
    }
}

TEST(CsvTokenizer, LineNumbersForLocationsAreClamped) {
    EXPECT_EQ(eou::io::location_line(5), 5);
    EXPECT_EQ(eou::io::location_line(std::int64_t{1} << 40), 2147483647);
}

// Every reader stops a newline-free input at the cap: exit 2 with the location, no output.
TEST(CsvTokenizer, ReadersRefuseDevZeroWithALocation) {
    const std::string out = eou::test::scratch_dir() + "devzero_out.csv";
    const std::string msg = "eou: error: /dev/zero:1:1: line is longer than 16777216 bytes; "
                            "expected a text file with one record per line";
    auto r = eou::test::run_cli({"run", "--model", eou::test::source_path("models/iscwsa-mwd-rev5.yaml"),
                                 "--survey", "/dev/zero", "--output", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
    r = eou::test::run_cli({"allan", "--input", "/dev/zero", "--rate", "1", "--output", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
    std::FILE *f = std::fopen(out.c_str(), "r");
    EXPECT_EQ(f, nullptr) << "partial output";
    if (f)
        std::fclose(f);
}

} // namespace

namespace {

// A byte source that hands out at most `step` bytes per call and counts the calls, like a pipe
// fed a few bytes at a time (eou run --follow).
struct Trickle {
    std::string text;
    std::size_t pos = 0, step = 1, calls = 0;
    std::size_t operator()(char *dst, std::size_t n) {
        ++calls;
        const std::size_t k = std::min({n, step, text.size() - pos});
        std::memcpy(dst, text.data() + pos, k);
        pos += k;
        return k;
    }
};

} // namespace

TEST(CsvTokenizer, ReadSomeSourceGivesEachLineOnceItsNewlineIsRead) {
    const std::string text = "\xEF\xBB\xBFmd,inc\r\n0,0\n\n10,1.5\r\n20,3";
    for (std::size_t step : {1u, 2u, 5u, 1000u}) {
        SCOPED_TRACE("step " + std::to_string(step));
        auto src = std::make_shared<Trickle>();
        src->text = text;
        src->step = step;
        LineReader r([src](char *d, std::size_t n) { return (*src)(d, n); }, "t.csv");
        std::vector<std::string> got;
        std::string_view line;
        std::size_t line_end = 0; // offset just past the newline of the line returned
        for (;;) {
            // has_line(): the next line needs no more input.
            const bool ready = r.has_line();
            const std::size_t calls = src->calls;
            if (!r.next(line)) break;
            if (ready) {
                EXPECT_EQ(src->calls, calls) << "has_line() but the source was read";
            }
            got.emplace_back(line);
            EXPECT_EQ(r.line_number(), static_cast<std::int64_t>(got.size()));
            const std::size_t nl = text.find('\n', line_end);
            line_end = nl == std::string::npos ? text.size() : nl + 1;
            // Nothing was read beyond the block holding the newline: the line came as soon as
            // it was complete, without waiting for more input.
            EXPECT_LT(src->pos, line_end + step) << "line " << got.size();
        }
        EXPECT_EQ(got, (std::vector<std::string>{"md,inc", "0,0", "", "10,1.5", "20,3"}));
    }
}
