// The fast %g formatter of io/table.cpp against std::to_chars (the reference).
#include "eou/io/table.hpp"

#include "eou/error.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string reference(double v, int digits) {
    char buf[64];
    auto r = std::to_chars(buf, buf + 64, v, std::chars_format::general, digits);
    return std::string(buf, r.ptr);
}

std::string ours(double v, int digits) {
    std::string s;
    eou::io::append_number(s, v, digits);
    return s;
}

TEST(AppendNumber, FixedCases) {
    EXPECT_EQ(ours(0.0, 10), "0");
    EXPECT_EQ(ours(-0.0, 10), "0");
    EXPECT_EQ(ours(8518.672126123, 10), "8518.672126");
    EXPECT_EQ(ours(1e-20, 10), "1e-20");
    EXPECT_EQ(ours(123456789012.0, 10), "1.23456789e+11");
    EXPECT_EQ(ours(0.0001, 10), "0.0001");
    EXPECT_EQ(ours(0.00001, 10), "1e-05");
    EXPECT_EQ(ours(9.99999999996, 10), "10");
    EXPECT_EQ(ours(-2244.326777, 10), "-2244.326777");
    EXPECT_EQ(ours(30.0, 10), "30");
    EXPECT_EQ(ours(1e9, 10), "1000000000");
    EXPECT_EQ(ours(1e10, 10), "1e+10");
}

// Random values over 40 decades: byte-identical to to_chars (correct rounding, like printf).
TEST(AppendNumber, MatchesToCharsOnRandomValues) {
    std::mt19937_64 g(12345);
    std::uniform_real_distribution<double> mant(1.0, 10.0), ex(-20, 20);
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double v = (i % 2 ? -1 : 1) * mant(g) * std::pow(10.0, std::floor(ex(g)));
        ASSERT_EQ(ours(v, 10), reference(v, 10)) << v;
        ASSERT_EQ(ours(v, 6), reference(v, 6)) << v;
    }
}

// Every precision of --precision, odd and even (the mantissa is written two digits at a time).
TEST(AppendNumber, MatchesToCharsAtEveryPrecision) {
    std::mt19937_64 g(2468);
    std::uniform_real_distribution<double> mant(1.0, 10.0), ex(-20, 20);
    for (int i = 0; i < 20000; ++i) {
        const double v = (i % 2 ? -1 : 1) * mant(g) * std::pow(10.0, std::floor(ex(g)));
        for (int digits = 1; digits <= 17; ++digits)
            ASSERT_EQ(ours(v, digits), reference(v, digits)) << v << " at " << digits;
    }
}

// Values at and next to a tie in the 10th significant digit (k + 0.5) 10^e, over the whole
// exponent range, and the extremes: the fast path must hand every uncertain case to to_chars.
TEST(AppendNumber, NearTiesSubnormalsAndExtremesMatchToChars) {
    std::mt19937_64 g(777);
    std::uniform_real_distribution<double> mant(1.0, 10.0), ex(-31, 31);
    for (int i = 0; i < 100000; ++i) {
        const auto k = static_cast<long long>(mant(g) * 1e9);
        const double v = (static_cast<double>(k) + 0.5) * std::pow(10.0, std::floor(ex(g)) * 10 - 9);
        if (!std::isfinite(v) || v == 0) continue;
        for (double w : {v, std::nextafter(v, 0.0), std::nextafter(v, 1e308), -v})
            ASSERT_EQ(ours(w, 10), reference(w, 10)) << w;
    }
    const double cases[] = {9.9999999995,      -9.9999999995,          99999999995.0,
                            9.99999999949999,  9.99999999950001,       1.00000000005,
                            2.00000000005,     123456789.05,           0.000123456789015,
                            1e-300,            -1e-300,                4.9e-324,
                            1e-310,            2.2250738585072014e-308, 2.2250738585072009e-308,
                            1.7976931348623157e308, 0.5,               1e22,
                            1e23,              5e-324};
    for (double v : cases)
        for (int d = 1; d <= 17; ++d)
            EXPECT_EQ(ours(v, d), reference(v, d)) << v << " at " << d << " digits";
    EXPECT_EQ(ours(-0.0, 10), "0"); // no "-0"
    EXPECT_EQ(ours(9.9999999995, 10), "9.999999999"); // the double is just below the tie
}

// Powers of ten and their neighbours, where the decimal exponent changes: the exponent is read
// from a table of (inexact below 1) powers, so both sides of each must still be right.
TEST(AppendNumber, PowersOfTenAndNeighboursMatchToChars) {
    for (int ex = -40; ex <= 40; ++ex) {
        const double p = std::pow(10.0, ex);
        double v = p;
        for (int step = 0; step < 4; ++step) v = std::nextafter(v, 0.0);
        for (int step = 0; step < 9; ++step, v = std::nextafter(v, 1e308))
            for (int d = 1; d <= 17; ++d) {
                ASSERT_EQ(ours(v, d), reference(v, d)) << v << " at " << d << " digits";
                ASSERT_EQ(ours(-v, d), reference(-v, d)) << -v << " at " << d << " digits";
            }
        // 9.99..95 10^(ex-1) style values that round up into the next decade
        for (int d = 1; d <= 15; ++d) {
            const double w = p * (1.0 - 0.4 * std::pow(10.0, -d));
            ASSERT_EQ(ours(w, d), reference(w, d)) << w << " at " << d << " digits";
        }
    }
}

} // namespace

// ---- Escaping: names from users (model short_name, file names, term codes) in every format ----

namespace {

using eou::io::Format;
using eou::io::Table;

std::string render(const Table& t, Format f) {
    std::ostringstream os;
    eou::io::write_table(os, t, f);
    return os.str();
}

std::vector<std::string> lines_of(const std::string& s) {
    std::vector<std::string> v;
    std::istringstream is(s);
    for (std::string l; std::getline(is, l);) v.push_back(l);
    return v;
}

Table hostile_table() {
    Table t;
    t.title = "well\nA | B";
    t.comments = {"model: ISCWSA\nMWD", "file: a\r\nb.csv", "bell\x07 del\x7f", "tab\tkept"};
    t.columns = {"md", "term", "note"};
    t.rows.push_back({1.5, std::string("A,B"), std::string("say \"hi\"")});
    t.rows.push_back({2.0, std::string("line1\nline2"), std::string("cr\rhere")});
    t.rows.push_back({3.0, std::string("pipe|x"), std::string("plain")});
    return t;
}

// Every line above the column line is a "# " comment; control characters are visible escapes.
TEST(TableEscaping, CsvCommentsStayOneMarkedLineEach) {
    const auto out = render(hostile_table(), Format::Csv);
    const auto l = lines_of(out);
    ASSERT_GE(l.size(), 5u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(l[i].rfind("# ", 0), 0u) << l[i];
    EXPECT_EQ(l[0], "# model: ISCWSA\\nMWD");
    EXPECT_EQ(l[1], "# file: a\\r\\nb.csv");
    EXPECT_EQ(l[2], "# bell\\x07 del\\x7f");
    EXPECT_EQ(l[3], "# tab\tkept");
    EXPECT_EQ(l[4], "md,term,note");
}

// RFC 4180: fields with , " CR or LF are quoted and inner quotes doubled.
TEST(TableEscaping, CsvCellsQuotedPerRfc4180) {
    const auto out = render(hostile_table(), Format::Csv);
    const auto body = out.substr(out.find("md,term,note\n") + 13);
    EXPECT_EQ(body, "1.5,\"A,B\",\"say \"\"hi\"\"\"\n"
                    "2,\"line1\nline2\",\"cr\rhere\"\n"
                    "3,pipe|x,plain\n");
}

TEST(TableEscaping, MarkdownPipesAndNewlinesEscaped) {
    const auto out = render(hostile_table(), Format::Markdown);
    const auto l = lines_of(out);
    EXPECT_EQ(l[0], "## well\\nA \\| B");
    EXPECT_EQ(l[2], "- model: ISCWSA\\nMWD");
    EXPECT_EQ(l[3], "- file: a\\r\\nb.csv");
    // Header, separator, then one line per row with exactly 4 unescaped pipes.
    std::size_t header = 0;
    while (header < l.size() && l[header].rfind("| md", 0) != 0) ++header;
    ASSERT_EQ(l.size(), header + 2 + 3);
    for (std::size_t i = header + 2; i < l.size(); ++i) {
        int pipes = 0;
        for (std::size_t k = 0; k < l[i].size(); ++k)
            if (l[i][k] == '|' && (k == 0 || l[i][k - 1] != '\\')) ++pipes;
        EXPECT_EQ(pipes, 4) << l[i];
    }
    EXPECT_EQ(l[header + 3], "| 2 | line1\\nline2 | cr\\rhere |");
    EXPECT_EQ(l[header + 4], "| 3 | pipe\\|x | plain |");
}

// Control characters and bytes that are not UTF-8 still give a document nlohmann parses;
// valid text (including multi-byte UTF-8) round-trips exactly, bad bytes become U+FFFD.
TEST(TableEscaping, JsonValidWhateverTheBytes) {
    Table t = hostile_table();
    t.title = "bad \xff\xfe byte";
    t.comments.push_back("latin1 caf\xe9, utf8 caf\xc3\xa9");
    t.columns.push_back("n\xc3\xb8rd \x80");
    t.rows[0].push_back(std::string("truncated \xe2\x82"));
    const auto out = render(t, Format::Json);
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(out)) << out;
    EXPECT_EQ(j["title"], "bad \xef\xbf\xbd\xef\xbf\xbd byte");
    EXPECT_EQ(j["meta"][0], "model: ISCWSA\nMWD");
    EXPECT_EQ(j["meta"][2], "bell\x07 del\x7f");
    EXPECT_EQ(j["meta"][4], "latin1 caf\xef\xbf\xbd, utf8 caf\xc3\xa9");
    EXPECT_EQ(j["columns"][3], "n\xc3\xb8rd \xef\xbf\xbd");
    EXPECT_EQ(j["rows"][0]["term"], "A,B");
    EXPECT_EQ(j["rows"][1]["term"], "line1\nline2");
    EXPECT_EQ(j["rows"][0]["n\xc3\xb8rd \xef\xbf\xbd"], "truncated \xef\xbf\xbd");
    EXPECT_NE(out.find("\\u0007"), std::string::npos); // control characters as \uXXXX
    EXPECT_EQ(out.find('\x07'), std::string::npos);
}

// Ordinary text is written exactly as before (the goldens depend on it).
TEST(TableEscaping, OrdinaryTextUnchanged) {
    Table t;
    t.title = "Run";
    t.comments = {"model: ISCWSA MWD Rev5 (1-sigma, m^2)", "unicode: \xc3\xb8 \xce\xbc"};
    t.columns = {"md_m", "term"};
    t.rows.push_back({100.0, std::string("ABXY-TI1S")});
    EXPECT_EQ(render(t, Format::Csv), "# model: ISCWSA MWD Rev5 (1-sigma, m^2)\n"
                                      "# unicode: \xc3\xb8 \xce\xbc\nmd_m,term\n100,ABXY-TI1S\n");
    EXPECT_EQ(render(t, Format::Markdown),
              "## Run\n\n- model: ISCWSA MWD Rev5 (1-sigma, m^2)\n- unicode: \xc3\xb8 \xce\xbc\n\n"
              "| md_m | term |\n|---|---|\n| 100 | ABXY-TI1S |\n");
    EXPECT_NE(render(t, Format::Json).find("\n    \"unicode: \xc3\xb8 \xce\xbc\"\n"),
              std::string::npos);
}

} // namespace

namespace {

using namespace eou::io;

std::string with_trailer(Format format, std::size_t rows) {
    std::ostringstream out;
    TableWriter::Options o;
    o.title = format == Format::Csv ? "" : "Run";
    TableWriter w(out, format, {"head: one"}, {"md", "qc"}, o);
    for (std::size_t i = 0; i < rows; ++i) w.row({static_cast<double>(i + 1), std::string("ok")});
    w.finish({"stations: 2 read", "bell\x07|x"});
    return out.str();
}

} // namespace

// Trailing comments (a streamed table's counts, known only at the end): after the rows,
// marked as the header comments are, one line each; JSON keeps them under "summary".
TEST(TableTrailer, CsvCommentLinesAfterTheRows) {
    EXPECT_EQ(with_trailer(Format::Csv, 2),
              "# head: one\nmd,qc\n1,ok\n2,ok\n# stations: 2 read\n# bell\\x07|x\n");
    EXPECT_EQ(with_trailer(Format::Csv, 0),
              "# head: one\nmd,qc\n# stations: 2 read\n# bell\\x07|x\n");
}

TEST(TableTrailer, MarkdownListAfterTheTable) {
    EXPECT_EQ(with_trailer(Format::Markdown, 1),
              "## Run\n\n- head: one\n\n| md | qc |\n|---|---|\n| 1 | ok |\n\n- stations: 2 read\n"
              "- bell\\x07\\|x\n");
}

TEST(TableTrailer, JsonSummaryAfterTheRows) {
    for (std::size_t rows : {0u, 2u}) {
        const std::string out = with_trailer(Format::Json, rows);
        nlohmann::json j;
        ASSERT_NO_THROW(j = nlohmann::json::parse(out)) << out;
        EXPECT_EQ(j["rows"].size(), rows);
        ASSERT_EQ(j["summary"].size(), 2u) << out;
        EXPECT_EQ(j["summary"][0], "stations: 2 read");
        EXPECT_EQ(j["summary"][1], "bell\x07|x");
        EXPECT_LT(out.find("\"rows\""), out.find("\"summary\""));
    }
    // Without a trailer the document is as before: no "summary" key.
    std::ostringstream out;
    TableWriter w(out, Format::Json, {}, {"md"});
    w.finish();
    EXPECT_EQ(nlohmann::json::parse(out.str()).count("summary"), 0u);
}

namespace {

using namespace eou::io;

// A table of `rows` rows of 20 number cells and a text cell, written one of four ways: cell by
// cell (number), a row's numbers at once (numbers), in parts of a few rows each formatted
// apart and appended in order (part/append), as `eou run` does on two threads, or with the
// first cell formatted once by the writer and written from that into the parts (format, then
// number(Formatted)).
enum class Way { Cells, Numbers, Parts, Formatted };

std::string table_written(Format format, Way way, std::size_t rows, bool allow_non_finite,
                          const std::vector<std::string>& select = {}) {
    std::vector<std::string> columns;
    for (int c = 0; c < 20; ++c) columns.push_back("c" + std::to_string(c));
    columns.push_back("note");
    std::ostringstream out;
    TableWriter::Options o;
    o.reject_non_finite = !allow_non_finite;
    o.select = select;
    TableWriter w(out, format, {"head"}, columns, o);
    std::mt19937_64 g(99);
    std::uniform_real_distribution<double> mant(-10.0, 10.0), ex(-12, 12);
    TableWriter part = w.part();
    for (std::size_t r = 0; r < rows; ++r) {
        double v[20];
        for (double& x : v) x = mant(g) * std::pow(10.0, std::floor(ex(g)));
        v[3] = 0.0;
        if (allow_non_finite && r % 7 == 3) v[r % 20] = r % 2 ? std::nan("") : -HUGE_VAL;
        TableWriter& dst = way == Way::Parts || way == Way::Formatted ? part : w;
        dst.begin_row();
        if (way == Way::Cells) {
            for (double x : v) dst.number(x);
        } else if (way == Way::Formatted) {
            const TableWriter::Formatted first = w.format(v[0]);
            dst.number(first);
            dst.numbers(v + 1, 19);
        } else {
            dst.numbers(v, 20);
        }
        dst.text(r % 5 ? "plain" : "a,\"quoted\"|cell");
        dst.end_row();
        if ((way == Way::Parts || way == Way::Formatted) && (r % 3 == 2 || r + 1 == rows))
            w.append(part);
    }
    w.finish({"done"});
    return out.str();
}

} // namespace

// numbers(), part()/append() and number(format(v)) give the bytes of number() cell by cell, in every format, with
// a column selection, and with non-finite cells (written) across the 64 KiB flushes.
TEST(TableWriterFast, NumbersAndPartsWriteTheSameBytesAsCells) {
    for (Format f : {Format::Csv, Format::Markdown, Format::Json})
        for (bool non_finite : {false, true})
            for (const std::vector<std::string>& sel :
                 {std::vector<std::string>{}, std::vector<std::string>{"note", "c2", "c19"}}) {
                const std::string cells = table_written(f, Way::Cells, 3000, non_finite, sel);
                ASSERT_GT(cells.size(), 100000u); // past a flush
                EXPECT_EQ(table_written(f, Way::Numbers, 3000, non_finite, sel), cells);
                EXPECT_EQ(table_written(f, Way::Parts, 3000, non_finite, sel), cells);
                EXPECT_EQ(table_written(f, Way::Formatted, 3000, non_finite, sel), cells);
            }
    EXPECT_EQ(table_written(Format::Json, Way::Parts, 0, false), table_written(Format::Json, Way::Cells, 0, false));
}

// A non-finite number refused by numbers() names its column, as number() does.
TEST(TableWriterFast, NumbersRefuseNonFiniteNamingTheColumn) {
    std::ostringstream out;
    TableWriter w(out, Format::Csv, {}, {"a", "b", "c"});
    w.begin_row();
    const double v[3] = {1.0, 2.0, std::nan("")};
    try {
        w.numbers(v, 3);
        FAIL() << "no error";
    } catch (const eou::NumericError& e) {
        EXPECT_NE(std::string(e.what()).find("column 'c'"), std::string::npos) << e.what();
    }
}

// The stream sees the same bytes at the same points (flushes) whether rows are written one
// by one or appended from parts: what reaches a pipe before an error is the same.
TEST(TableWriterFast, AppendFlushesWhereRowByRowWouldHave) {
    struct CountingBuf : std::stringbuf {
        std::vector<std::size_t> writes;
        std::streamsize xsputn(const char* s, std::streamsize n) override {
            writes.push_back(static_cast<std::size_t>(n));
            return std::stringbuf::xsputn(s, n);
        }
    };
    auto writes = [](bool parts) {
        CountingBuf buf;
        std::ostream os(&buf);
        TableWriter w(os, Format::Csv, {}, {"x", "y"});
        TableWriter part = w.part();
        for (int r = 0; r < 20000; ++r) {
            TableWriter& dst = parts ? part : w;
            dst.begin_row();
            dst.number(r * 1.25);
            dst.number(1.0 / (r + 1));
            dst.end_row();
            if (parts && r % 100 == 99) w.append(part);
        }
        return buf.writes; // before finish: the flushes made while writing
    };
    const auto one = writes(false);
    ASSERT_GT(one.size(), 3u);
    EXPECT_EQ(writes(true), one);
}
