// eou report: the HTML is well-formed and self-contained (no http references), every
// plot has axes, ticks and labels, Markdown mode writes standalone SVG files, the overlap
// section appears for several surveys, tolerances drive the exit code, the small example is a
// golden file modulo the date, version and source folder, bad inputs exit 2 with no file left.
#include "eou/svg_plot.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/report.hpp"
#include "test_util.hpp"

#include "eou/svg_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using eou::test::read_file;
using eou::test::run_cli;
using eou::test::source_path;

// Minimal XML well-formedness: every start tag is closed in order (void tags self-closed),
// attribute quotes balanced. The report is written as XHTML-compatible HTML5 on purpose.
std::string check_well_formed(const std::string &s) {
    std::vector<std::string> stack;
    std::size_t i = 0;
    while ((i = s.find('<', i)) != std::string::npos) {
        if (s.compare(i, 9, "<!DOCTYPE") == 0) {
            i = s.find('>', i);
            continue;
        }
        const std::size_t end = s.find('>', i);
        if (end == std::string::npos)
            return "unterminated tag at " + std::to_string(i);
        std::string tag = s.substr(i + 1, end - i - 1);
        i = end + 1;
        if (std::count(tag.begin(), tag.end(), '"') % 2)
            return "unbalanced quotes in <" + tag + ">";
        if (tag.empty())
            return "empty tag";
        if (tag[0] == '/') {
            const std::string name = tag.substr(1);
            if (stack.empty() || stack.back() != name)
                return "</" + name + "> closes <" + (stack.empty() ? "" : stack.back()) + ">";
            stack.pop_back();
            continue;
        }
        if (tag.back() == '/')
            continue; // self-closed
        stack.push_back(tag.substr(0, tag.find_first_of(" \n")));
    }
    return stack.empty() ? "" : "unclosed <" + stack.back() + ">";
}

std::vector<std::string> svgs(const std::string &html) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while ((i = html.find("<svg", i)) != std::string::npos) {
        const std::size_t e = html.find("</svg>", i);
        out.push_back(html.substr(i, e - i + 6));
        i = e;
    }
    return out;
}

// Axis frame, >= 2 tick labels per axis, non-empty x and y labels.
void expect_axes(const std::string &svg, const std::string &where) {
    EXPECT_NE(svg.find("fill=\"none\" stroke=\"black\""), std::string::npos) << where;
    const std::regex ylabel(R"(rotate\(-90[^>]*>([^<]+)</text>)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, ylabel)) << where << ": no y label";
    EXPECT_FALSE(m[1].str().empty());
    const std::regex yticks(R"(text-anchor="end">[-0-9.e]+</text>)");
    EXPECT_GE(
        std::distance(std::sregex_iterator(svg.begin(), svg.end(), yticks), std::sregex_iterator()),
        2)
        << where << ": y tick labels";
    const std::regex xticks(R"(text-anchor="middle">[-0-9.e]+</text>)");
    EXPECT_GE(
        std::distance(std::sregex_iterator(svg.begin(), svg.end(), xticks), std::sregex_iterator()),
        2)
        << where << ": x tick labels";
    const std::regex xlabel(R"(text-anchor="middle">[^<]*\([^<]*\)</text>)"); // "MD (m)"
    EXPECT_TRUE(std::regex_search(svg, xlabel)) << where << ": x label with unit";
}

std::vector<std::string> example_args(const std::string &out) {
    return {"report",
            "--model",
            source_path("models/rst-inclinometer-probe.yaml"),
            "--model",
            source_path("models/stim300.yaml"),
            "--survey",
            source_path("surveys/thesis-wellbore-1.csv"),
            "--tolerance",
            "h=10cm",
            "--policy", // the golden report judges the instrument (the default is as-built)
            "capability",
            "--date",
            "2026-01-01",
            "--output",
            out};
}

TEST(Report, HtmlWellFormedSelfContainedWithAxes) {
    const std::string out = eou::test::temp_dir() + "/r.html";
    const auto r = run_cli(example_args(out));
    ASSERT_LE(r.exit_code, 1) << r.err;
    const std::string html = read_file(out);
    EXPECT_EQ(check_well_formed(html), "");
    EXPECT_EQ(html.find("http"), std::string::npos) << "external reference";
    EXPECT_EQ(html.find("src="), std::string::npos);
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_NE(html.find("@page { size: A4"), std::string::npos);
    for (const char *s :
         {"Error models", "DSFS", "Survey summary", "Error budget at TD", "Station table",
          "Tolerances", "Plan view", "Vertical section", "model hash", "SHA-256"})
        EXPECT_NE(html.find(s), std::string::npos) << s;
    const auto plots = svgs(html);
    EXPECT_EQ(plots.size(), 6u); // N, E, TVD, horizontal, plan, section
    for (std::size_t i = 0; i < plots.size(); ++i)
        expect_axes(plots[i], "plot " + std::to_string(i + 1));
    // Unique clip ids: every plot clips to its own frame.
    EXPECT_NE(html.find("id=\"clip1\""), std::string::npos);
    EXPECT_NE(html.find("id=\"clip6\""), std::string::npos);
}

// The report equals its golden file with the date, the version and the source root masked
// (EOU_UPDATE_GOLDEN=1 rewrites the file; check the diff).
void expect_golden(const std::string &report, const std::string &golden) {
    std::string s = std::regex_replace(report, std::regex("<td>date</td><td>[^<]*</td>"),
                                       "<td>date</td><td>DATE</td>");
    s = std::regex_replace(s, std::regex("eou [0-9]+\\.[0-9]+\\.[0-9]+[^ <]*"), "eou VERSION");
    const std::string src = source_path("");
    for (std::size_t p; (p = s.find(src)) != std::string::npos;)
        s.replace(p, src.size(), "SRC/");
    const std::string golden_path = source_path(golden);
    if (std::getenv("EOU_UPDATE_GOLDEN"))
        eou::test::write_file(golden_path, s);
    EXPECT_EQ(s, read_file(golden_path))
        << "regenerate with EOU_UPDATE_GOLDEN=1 after checking the diff";
}

TEST(Report, GoldenModuloDate) {
    const std::string out = eou::test::temp_dir() + "/golden.html";
    const auto r = run_cli(example_args(out));
    ASSERT_LE(r.exit_code, 1) << r.err;
    std::string html = read_file(out);
    expect_golden(html, "tests/data/report/golden.html");
}

// The anti-collision section (eou report --offset): the standard-set reference against offsets
// 01 and 03 (tests/data/clearance/README.md). Golden modulo date, version and source folder;
// the summary table carries eou clearance's minimum SF and status, and the report's exit status
// is eou clearance's for the same inputs and policy (03 is below stop; 01 only caution; a
// policy with stop 0.4 passes both).
TEST(Report, AntiCollisionSectionGoldenAndVerdict) {
    // Relative to the source root (the tests' working directory): the legend boxes are sized by
    // the file names, so an absolute path would tie the golden to where the tree is checked out.
    const std::string data = "tests/data/clearance/";
    const std::string model = data + "iscwsa-mwd-rev4-clearance-set.yaml";
    const std::string ref = data + "surveys/reference-well.csv";
    const std::string o1 = data + "surveys/01-well.csv", o3 = data + "surveys/03-well.csv";
    const std::string out = eou::test::temp_dir() + "/anti-collision.html";
    auto report = [&](std::vector<std::string> offsets, const std::string &policy) {
        std::vector<std::string> a = {"report", "--model", model, "--survey", ref,
                                      "--date", "2026-01-01", "--output", out};
        for (const auto &x : offsets) {
            a.push_back("--offset");
            a.push_back(x);
        }
        if (!policy.empty()) {
            a.push_back("--clearance-policy");
            a.push_back(policy);
        }
        return run_cli(a);
    };
    auto clearance = [&](std::vector<std::string> offsets, const std::string &policy) {
        std::vector<std::string> a = {"clearance", "--reference", ref, "--model", model};
        for (const auto &x : offsets) {
            a.push_back("--offset");
            a.push_back(x);
        }
        if (!policy.empty()) {
            a.push_back("--policy");
            a.push_back(policy);
        }
        return run_cli(a);
    };
    const auto r = report({o1, o3}, "");
    const auto c = clearance({o1, o3}, "");
    ASSERT_EQ(c.exit_code, 1) << c.err;
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    std::string html = read_file(out);
    EXPECT_NE(html.find("Anti-collision"), std::string::npos);
    for (const char *s : {"Separation factor vs reference MD", "Plan view of the wells",
                          "Travelling cylinder"})
        EXPECT_NE(html.find(s), std::string::npos) << s;
    // eou clearance's summaries: "min SF X at ref MD Y m, offset MD Z m: status".
    const std::regex sum("summary: ([^:]*): min SF ([^ ]+) at ref MD [^,]+, offset MD [^:]+: (\\w+)");
    std::size_t n = 0;
    for (std::sregex_iterator it(c.out.begin(), c.out.end(), sum), end; it != end; ++it, ++n) {
        const std::string row = "<td>" + (*it)[1].str() + "</td><td>" + (*it)[2].str() + "</td>";
        EXPECT_NE(html.find(row), std::string::npos) << row;
        EXPECT_NE(html.find("<td>" + (*it)[3].str() + "</td></tr>"), std::string::npos);
    }
    EXPECT_EQ(n, 2u);
    expect_golden(html, "tests/data/report/anti-collision.html");

    // Verdicts agree: 01 alone is caution (exit 0); stop at 0.4 passes 03 too.
    EXPECT_EQ(report({o1}, "").exit_code, 0);
    EXPECT_EQ(clearance({o1}, "").exit_code, 0);
    const std::string pol = eou::test::scratch_dir() + "stop-0.4.txt";
    eou::test::write_file(pol, "stop: 0.4\ncaution: 1.5\n");
    EXPECT_EQ(clearance({o1, o3}, pol).exit_code, 0);
    EXPECT_EQ(report({o1, o3}, pol).exit_code, 0);
    // The reference as its program (its survey is the first --survey): its sidetrack as an
    // offset, as eou clearance --reference PROGRAM --offset SIDETRACK computes it.
    const std::string prog = data + "programs/reference.program.yaml";
    const std::string side = data + "programs/sidetrack.program.yaml";
    const auto rs = run_cli({"report", "--program", prog, "--survey", ref, "--offset", side,
                             "--date", "2026-01-01", "--output", out});
    const auto cs = run_cli({"clearance", "--reference", prog, "--offset", side});
    ASSERT_EQ(cs.exit_code, 1) << cs.err;
    EXPECT_EQ(rs.exit_code, 1) << rs.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(cs.out, m, sum)) << cs.out;
    const std::string html_side = read_file(out);
    EXPECT_NE(html_side.find("<td>" + m[1].str() + "</td><td>" + m[2].str() + "</td>"),
              std::string::npos);
    EXPECT_NE(html_side.find("deepest common point"), std::string::npos);
    // Without a survey to be the reference: refused.
    EXPECT_EQ(run_cli({"report", "--model", model, "--offset", o1, "--output", out}).exit_code, 2);
}

TEST(Report, MarkdownWritesStandaloneSvgs) {
    const std::string dir = eou::test::temp_dir();
    auto args = example_args(dir + "/rep.md");
    const auto r = run_cli(args);
    ASSERT_LE(r.exit_code, 1) << r.err;
    const std::string md = read_file(dir + "/rep.md");
    EXPECT_NE(md.find("![Figure 1."), std::string::npos);
    for (int i = 1; i <= 6; ++i) {
        const std::string svg = read_file(dir + "/rep-" + std::to_string(i) + ".svg");
        EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
        EXPECT_EQ(check_well_formed(svg), "");
        expect_axes(svg, "rep-" + std::to_string(i) + ".svg");
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/rep-7.svg"));
}

TEST(Report, ToleranceExitCode) {
    const std::string dir = eou::test::temp_dir();
    auto a = example_args(dir + "/a.html");
    a[8] = "h=100m";
    EXPECT_EQ(run_cli(a).exit_code, 0);
    a[8] = "h=0.1mm";
    const auto r = run_cli(a);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(read_file(dir + "/a.html").find("FAIL"), std::string::npos);
}

TEST(Report, OverlapSectionForSeveralSurveys) {
    const std::string dir = eou::test::temp_dir();
    const std::string d = "tests/data/overlap/";
    std::vector<std::string> a = {"report",
                                  "--model",
                                  source_path(d + "column.yaml"),
                                  "--survey",
                                  source_path(d + "col1.csv"),
                                  "--survey",
                                  source_path(d + "col3.csv"),
                                  "--output",
                                  dir + "/o.html"};
    auto r = run_cli(a);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(read_file(dir + "/o.html").find("add --diameter"), std::string::npos);
    for (const char *x : {"--spacing", "0.75m", "--diameter", "1.2m", "--min-overlap", "0.8m"})
        a.push_back(x);
    r = run_cli(a);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::string html = read_file(dir + "/o.html");
    EXPECT_EQ(check_well_formed(html), "");
    EXPECT_NE(html.find("Column overlap"), std::string::npos);
    EXPECT_NE(html.find("<td>PASS</td>"), std::string::npos);
    EXPECT_EQ(svgs(html).size(), 6u * 2 + 2);
    EXPECT_EQ(html.find("http"), std::string::npos);
}

TEST(Report, BadInputsLeaveNoFile) {
    const std::string dir = eou::test::temp_dir();
    auto a = example_args(dir + "/x.pdf");
    auto r = run_cli(a);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(".html or .md"), std::string::npos) << r.err;
    a = example_args(dir + "/x.html");
    a[8] = "h=5parsecs";
    r = run_cli(a);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    const std::string bad = eou::test::temp_dir() + "/bad.csv";
    eou::test::write_file(bad, "md,inc,azi\n0,0,0\n10,abc,0\n");
    a = example_args(dir + "/x.html");
    a[6] = bad;
    r = run_cli(a);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(bad + ":3:"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

// eou report --logs: inclinometer logs read as eou batch reads them; a site summary table with
// the batch summary's numbers and verdicts (same evaluator), then one compact section per hole
// (summary, plan view, tolerances: one plot per hole).
TEST(Report, SiteReportFromInclinometerLogs) {
    const std::string dir = eou::test::temp_dir();
    const auto r = run_cli({"report", "--model", source_path("models/rst-inclinometer-probe.yaml"),
                            "--logs", source_path("tests/data/inclinometer-forms"), "--logs",
                            source_path("tests/data/batch/a0a180_hand.csv"), "-t", "h=1:76",
                            "--date", "D", "-o", dir + "/site.html"});
    // h = 1:76: P7's worst utilisation is 0.99768 * 76/75 = 1.011 (FAIL); HA and HD 0.9915.
    ASSERT_EQ(r.exit_code, 1) << r.err;
    const std::string html = read_file(dir + "/site.html");
    EXPECT_EQ(check_well_formed(html), "");
    EXPECT_EQ(svgs(html).size(), 4u) << "the site's toe offsets, then one plan view per hole";
    const auto site = html.find("Site summary");
    ASSERT_NE(site, std::string::npos);
    EXPECT_LT(site, html.find("Error models")) << "the site summary comes first";
    for (const char *s : {"<td>HA</td><td>5.00</td><td>0.071</td><td>1:70</td>",
                          "<td>HD</td><td>5.00</td><td>0.071</td><td>1:70</td>",
                          "<td>P7</td><td>3.50</td><td>0.017</td><td>1:202</td>", "Hole HA",
                          "verdict (as-built)"})
        EXPECT_NE(html.find(s), std::string::npos) << s;
    // The verdicts equal eou batch's for the same logs, model and tolerance.
    const auto b = run_cli({"batch", source_path("tests/data/inclinometer-forms"),
                            source_path("tests/data/batch/a0a180_hand.csv"), "--model",
                            source_path("models/rst-inclinometer-probe.yaml"), "-t", "h=1:76",
                            "--out-dir", dir + "/batch"});
    EXPECT_EQ(b.exit_code, 1) << b.err;
    const std::string summary = read_file(dir + "/batch/summary.csv");
    auto row = [](const std::string &text, const std::string &start, const std::string &end) {
        const auto p = text.find(start);
        return p == std::string::npos ? std::string() : text.substr(p, text.find(end, p + 1) - p);
    };
    for (const char *hole : {"HA", "HD"}) {
        EXPECT_NE(row(summary, std::string("\n") + hole + ",", "\n").find(",pass,as-built,"),
                  std::string::npos) << hole;
        EXPECT_NE(row(html, std::string("<td>") + hole + "</td>", "</tr>").find("PASS"),
                  std::string::npos) << hole;
    }
    EXPECT_NE(row(summary, "\nP7,", "\n").find(",FAIL,as-built,"), std::string::npos);
    EXPECT_NE(row(html, "<td>P7</td>", "</tr>").find("FAIL"), std::string::npos);
}

// Legends of plots with many series (20+ holes or pairs) stay inside the frame: more columns,
// then "… and N more"; every entry shown is inside the frame.
TEST(ReportPlots, LegendOfManySeriesStaysInTheFrame) {
    for (const std::size_t n : {3u, 24u, 200u}) {
        eou::svg::Plot p;
        p.x.label = "x";
        p.y.label = "y";
        for (std::size_t i = 0; i < n; ++i) {
            eou::svg::Series s;
            s.label = "hole C" + std::to_string(i + 1);
            s.x = {0.0, 1.0};
            s.y = {0.0, static_cast<double>(i)};
            p.series.push_back(s);
        }
        std::ostringstream o;
        eou::svg::write_svg(o, p);
        const std::string svg = o.str();
        std::smatch m;
        ASSERT_TRUE(std::regex_search(svg, m, std::regex("<rect x=\"([0-9.]+)\" y=\"([0-9.]+)\" width=\"([0-9.]+)\" height=\"([0-9.]+)\" fill=\"none\" stroke=\"black\"/>")));
        const double x0 = std::stod(m[1]), y0 = std::stod(m[2]);
        const double x1 = x0 + std::stod(m[3]), y1 = y0 + std::stod(m[4]);
        std::size_t labels = 0;
        const std::regex text("<text x=\"([0-9.]+)\" y=\"([0-9.]+)\">(hole C[0-9]+|\u2026 and [0-9]+ more)</text>");
        for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator(); ++it) {
            const double x = std::stod((*it)[1]), y = std::stod((*it)[2]);
            EXPECT_GE(x, x0) << n;
            std::size_t chars = 0;
            for (unsigned char c : (*it)[3].str()) chars += (c & 0xC0) != 0x80;
            EXPECT_LE(x + 6.6 * static_cast<double>(chars), x1 + 1) << n << " " << (*it)[3];
            EXPECT_GT(y, y0) << n;
            EXPECT_LT(y, y1) << n;
            ++labels;
        }
        if (n <= 24) EXPECT_EQ(labels, n) << "every entry fits";
        else EXPECT_NE(svg.find("more</text>"), std::string::npos);
    }
}


// Bounded work: a generated survey of 60000 stations gives a report no larger than a
// 3000-station one's order of size -- at most kMaxStationRows table rows (every k-th station and
// TD, said in the caption) and at most 4 * 1000 + 2 points per plotted line -- with the extremes
// of every curve kept (svg::drawn_points, svg_plot.hpp).
std::string generated_survey(std::size_t n) {
    std::string s = "# latitude_deg: 60\n# gravity_mps2: 9.80665\n# btotal_nT: 50000\n"
                    "# dip_deg: 72\n# declination_deg: 0\nmd,inc,azi\n";
    for (std::size_t k = 0; k < n; ++k) {
        const double inc = k == 0 ? 0.0 : std::min(85.0, 0.03 * static_cast<double>(k));
        s += std::to_string(10 * k) + "," + std::to_string(inc) + ",30\n";
    }
    return s;
}

std::size_t count_of(const std::string &s, const std::string &what) {
    std::size_t n = 0;
    for (std::size_t p = 0; (p = s.find(what, p)) != std::string::npos; p += what.size()) ++n;
    return n;
}

TEST(Report, LargeSurveyGivesABoundedReport) {
    const std::string dir = eou::test::temp_dir();
    const std::size_t n = 60000;
    eou::test::write_file(dir + "/big.csv", generated_survey(n));
    const auto r = run_cli({"report", "-m", source_path("models/iscwsa-mwd-rev5.yaml"), "-s",
                            dir + "/big.csv", "--date", "2026-01-01", "-o", dir + "/big.html"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string html = read_file(dir + "/big.html");
    EXPECT_LT(html.size(), 2u << 20) << "a 60000-station report should not grow with N";
    EXPECT_EQ(check_well_formed(html), "");
    // The station table: one row per step plus TD (the last MD, 599990 m) and the header row.
    const std::size_t step = (n + 2000 - 2) / (2000 - 1);
    EXPECT_NE(html.find("one station in " + std::to_string(step) + " of 60000, and TD"),
              std::string::npos);
    EXPECT_NE(html.find("<td>599990.00</td>"), std::string::npos) << "TD row kept";
    EXPECT_LE(count_of(html, "<tr"), 2000u + 200u) << "station table + the small tables";
    // Every station in a CSV beside the report, named in the caption, equal to eou run's columns.
    EXPECT_NE(html.find("all stations: big-stations-1.csv, beside this report"), std::string::npos);
    const auto full = eou::test::read_csv(dir + "/big-stations-1.csv");
    ASSERT_EQ(full.rows.size(), n);
    const auto run = run_cli({"run", "-m", source_path("models/iscwsa-mwd-rev5.yaml"), "-s",
                              dir + "/big.csv", "--columns", "md,cov_nn,sigma_n,horiz_major"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const std::string last = full.rows.back()[0] + "," + full.rows.back()[6] + "," +
                             full.rows.back()[12] + "," + full.rows.back()[15];
    EXPECT_NE(run.out.find("\n" + last + "\n"), std::string::npos) << last;
    for (const std::string &svg : svgs(html)) {
        std::size_t p = 0;
        while ((p = svg.find("points=\"", p)) != std::string::npos) {
            const std::size_t e = svg.find('"', p + 8);
            EXPECT_LE(count_of(svg.substr(p, e - p), ","), 4002u);
            p = e;
        }
    }
}

// The report streams its rows once and keeps each plotted series as a Decimator reduces it:
// for series of every length around the bound (and far past it), with plateaus, ties and
// spikes, the reduced series is exactly the points drawn_points() picks, and the SVG drawn from
// it is the SVG drawn from every point, byte for byte (axis ranges included).
TEST(Report, DecimatorGivesTheSvgOfEveryPoint) {
    std::uint64_t seed = 12345;
    auto next = [&seed] {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(seed >> 40) / static_cast<double>(1ull << 24);
    };
    for (const std::size_t n : {std::size_t{1}, std::size_t{2}, std::size_t{3999}, std::size_t{4000},
                                std::size_t{4001}, std::size_t{4002}, std::size_t{5003},
                                std::size_t{99999}, std::size_t{250007}}) {
        eou::svg::Series full;
        double y = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double r = next();
            y += r < 0.3 ? 0.0 : r - 0.65;         // plateaus (ties) and a random walk
            if (i % 9973 == 17) y += 50 * (r - 0.5); // spikes
            full.x.push_back(i % 3 == 0 ? static_cast<double>(i) : static_cast<double>(i) - 0.5 * r);
            full.y.push_back(y);
        }
        eou::svg::Decimator d(n);
        for (std::size_t i = 0; i < n; ++i) d.add(full.x[i], full.y[i]);
        eou::svg::Series reduced;
        d.take(reduced);
        const auto idx = eou::svg::drawn_points(full);
        ASSERT_EQ(reduced.x.size(), idx.size()) << n;
        ASSERT_EQ(reduced.y.size(), idx.size()) << n;
        for (std::size_t k = 0; k < idx.size(); ++k) {
            EXPECT_EQ(reduced.x[k], full.x[idx[k]]) << n << " point " << k;
            EXPECT_EQ(reduced.y[k], full.y[idx[k]]) << n << " point " << k;
        }
        auto svg_of = [](const eou::svg::Series &s) {
            eou::svg::Plot p;
            p.title = "t";
            p.series.push_back(s);
            eou::svg::Series other; // a second, short series: the ranges come from both
            other.x = {-3.0, 1.0};
            other.y = {0.5, -0.25};
            p.series.push_back(other);
            std::ostringstream o;
            eou::svg::write_svg(o, p);
            return o.str();
        };
        EXPECT_TRUE(svg_of(full) == svg_of(reduced)) << n << ": the SVGs differ";
    }
}

// Past kMaxStationRows the CSV of every station is streamed into the file the opener gives
// while the rows pass; it is the same file as the one held in Report::files without an opener,
// and Report::files names it in the same place.
TEST(Report, StationCsvStreamedThroughTheOpenerIsTheHeldOne) {
    const std::string dir = eou::test::temp_dir();
    eou::test::write_file(dir + "/big.csv", generated_survey(4500));
    eou::ReportInputs in;
    eou::ReportModel m;
    m.model = eou::io::load_model_file(source_path("models/iscwsa-mwd-rev5.yaml"));
    m.file = "mwd";
    in.models.push_back(std::move(m));
    eou::ReportSurvey s;
    std::ifstream f(dir + "/big.csv");
    s.survey = eou::io::read_survey_csv(f, dir + "/big.csv").survey;
    s.file = "big.csv";
    in.surveys.push_back(std::move(s));
    in.version = "test";
    in.date = "D";
    const eou::Report held = eou::make_report(in, eou::ReportFormat::Markdown, "r");
    std::vector<std::pair<std::string, std::unique_ptr<std::ostringstream>>> opened;
    const eou::Report streamed =
        eou::make_report(in, eou::ReportFormat::Markdown, "r", [&](const std::string &name) -> std::ostream & {
            opened.emplace_back(name, std::make_unique<std::ostringstream>());
            return *opened.back().second;
        });
    ASSERT_EQ(held.files.size(), streamed.files.size());
    ASSERT_EQ(opened.size(), 1u);
    std::size_t seen = 0;
    for (std::size_t i = 0; i < held.files.size(); ++i) {
        EXPECT_EQ(held.files[i].name, streamed.files[i].name);
        EXPECT_FALSE(held.files[i].streamed);
        if (streamed.files[i].streamed) {
            ++seen;
            EXPECT_EQ(opened[0].first, streamed.files[i].name);
            EXPECT_TRUE(held.files[i].content == opened[0].second->str()) << held.files[i].name;
            EXPECT_EQ(held.files[i].name, "r-stations-1.csv");
        } else {
            EXPECT_TRUE(held.files[i].content == streamed.files[i].content) << held.files[i].name;
        }
    }
    EXPECT_EQ(seen, 1u);
    const std::string csv = opened[0].second->str();
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4500 + 1 + 3)
        << "rows, the column header, three comment lines";
    std::filesystem::remove_all(dir);
}

TEST(Report, PlotDecimationKeepsEveryExtreme) {
    eou::svg::Series small;
    for (int i = 0; i < 4000; ++i) {
        small.x.push_back(i);
        small.y.push_back(i % 7);
    }
    EXPECT_EQ(eou::svg::drawn_points(small).size(), 4000u) << "small series drawn whole";
    eou::svg::Series s;
    const std::size_t n = 100000;
    for (std::size_t i = 0; i < n; ++i) {
        s.x.push_back(static_cast<double>(i));
        s.y.push_back(std::sin(0.01 * static_cast<double>(i)));
    }
    s.y[54321] = 1000.0; // a spike, and a dip
    s.y[777] = -1000.0;
    const auto d = eou::svg::drawn_points(s);
    EXPECT_LE(d.size(), 4002u);
    EXPECT_TRUE(std::is_sorted(d.begin(), d.end()));
    EXPECT_EQ(std::adjacent_find(d.begin(), d.end()), d.end()) << "no index twice";
    EXPECT_EQ(d.front(), 0u);
    EXPECT_EQ(d.back(), n - 1);
    for (std::size_t keep : {std::size_t{54321}, std::size_t{777}})
        EXPECT_TRUE(std::binary_search(d.begin(), d.end(), keep)) << keep;
}

} // namespace
