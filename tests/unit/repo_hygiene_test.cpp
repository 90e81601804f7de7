// Repository hygiene: everything the sources, README and docs cite lies inside the repository.
//
// A person who clones eou has the tree and the published literature, nothing else. So:
//  - no source, README, doc, model, test-data note or script points at files outside the tree
//    ("../shared/..."),
//  - source comments cite no issue-tracker numbers ("issue 12"),
//  - every citation "docs/<file>.md §N.M", wherever it is written, names a file under docs/
//    and a section heading that exists in it (docs/style.md, "Citations"). Headings are
//    Markdown lines "## N. Title" or "### N.M Title"; §N.M matches the heading numbered N.M.
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using eou::test::source_path;

namespace {

struct Line {
    std::string file; // relative to the source root
    int number = 0;   // 1-based
    std::string text;
};

bool has_extension(const fs::path& p, const std::set<std::string>& exts) {
    return exts.count(p.extension().string()) > 0;
}

// Text files below `relative` (a file or a folder) with one of `exts`, as numbered lines.
std::vector<Line> lines_under(const std::string& relative, const std::set<std::string>& exts) {
    std::vector<Line> out;
    const fs::path root = source_path("");
    const fs::path start = source_path(relative);
    std::vector<fs::path> files;
    if (fs::is_regular_file(start)) {
        files.push_back(start);
    } else if (fs::is_directory(start)) {
        for (const auto& entry : fs::recursive_directory_iterator(start)) {
            if (entry.is_regular_file() && has_extension(entry.path(), exts)) {
                files.push_back(entry.path());
            }
        }
    }
    for (const auto& f : files) {
        std::ifstream in(f);
        std::string text;
        int n = 0;
        const std::string rel = fs::relative(f, root).generic_string();
        while (std::getline(in, text)) {
            out.push_back({rel, ++n, text});
        }
    }
    return out;
}

const std::set<std::string> kSourceExts = {".cpp", ".hpp", ".h", ".cc", ".txt"};
const std::set<std::string> kDocExts = {".md"};

// Sources, README, docs, and the comments and provenance notes of models, surveys, test data,
// test cases and scripts.
std::vector<Line> cited_text() {
    std::vector<Line> all = lines_under("src", kSourceExts);
    auto add = [&all](const std::string& where, const std::set<std::string>& exts) {
        for (auto& l : lines_under(where, exts)) all.push_back(std::move(l));
    };
    add("README.md", {});
    add("docs", kDocExts);
    add("models", {".yaml"});
    add("surveys", {".csv"});
    add("tests/data", {".md", ".yaml"});
    add("tests/cases", {".yaml"});
    add("tests/cli/cases.yaml", {});
    add("scripts", {"", ".sh", ".py"});
    return all;
}

// Section numbers ("1", "2.5", "10.1") of the Markdown headings of one docs file.
std::set<std::string> headings_of(const std::string& docs_file) {
    std::set<std::string> sections;
    static const std::regex heading(R"(^#{1,6}\s+([0-9]+(?:\.[0-9]+)*)\.?(?:\s|$))");
    for (const auto& l : lines_under(docs_file, {})) {
        std::smatch m;
        if (std::regex_search(l.text, m, heading)) sections.insert(m[1]);
    }
    return sections;
}

std::string where(const Line& l) { return l.file + ":" + std::to_string(l.number) + ": "; }

} // namespace

TEST(RepoHygiene, ScannedTreeIsNotEmpty) {
    // Guards the tests below against passing vacuously on a wrong working directory.
    EXPECT_GT(lines_under("src", kSourceExts).size(), 10000u);
    EXPECT_GT(lines_under("docs", kDocExts).size(), 500u);
    EXPECT_GT(lines_under("README.md", {}).size(), 50u);
}

TEST(RepoHygiene, NothingPointsOutsideTheRepository) {
    std::ostringstream hits;
    for (const auto& l : cited_text()) {
        if (l.text.find("../shared") != std::string::npos ||
            l.text.find("/work/shared") != std::string::npos) {
            hits << where(l) << l.text << "\n";
        }
    }
    EXPECT_EQ(hits.str(), "") << "files outside the repository are cited";
}

TEST(RepoHygiene, SourcesCiteNoIssueNumbers) {
    static const std::regex issue(R"([Ii]ssue\s*#?\s*[0-9])");
    std::ostringstream hits;
    for (const auto& l : lines_under("src", kSourceExts)) {
        if (l.text.find("ssue") == std::string::npos) continue; // std::regex is slow
        if (std::regex_search(l.text, issue)) hits << where(l) << l.text << "\n";
    }
    EXPECT_EQ(hits.str(), "") << "cite docs/ or a published source, not an issue number";
}

TEST(RepoHygiene, DocsCitationsNameExistingFilesAndSections) {
    // "docs/error-model.md §2.5", "docs/ipm-yaml.md §4, §6", "docs/error-model.md §2.2–§2.7",
    // "docs/ipm-yaml.md §4/§6": the file, then a list of § numbers joined by , – - / or "and".
    static const std::regex citation(
        R"(docs/([A-Za-z0-9_.-]+\.md)((?:\s*(?:,|/|–|-|and)?\s*§\s*[0-9]+(?:\.[0-9]+)*)*))");
    static const std::regex section(R"(§\s*([0-9]+(?:\.[0-9]+)*))");
    std::map<std::string, std::set<std::string>> cache;
    std::ostringstream bad;
    int citations = 0, sections = 0;
    for (const auto& l : cited_text()) {
        if (l.text.find("docs/") == std::string::npos) continue; // std::regex is slow
        for (std::sregex_iterator it(l.text.begin(), l.text.end(), citation), end; it != end;
             ++it) {
            ++citations;
            const std::string file = "docs/" + (*it)[1].str();
            if (!fs::is_regular_file(source_path(file))) {
                bad << where(l) << file << " does not exist\n";
                continue;
            }
            if (!cache.count(file)) cache[file] = headings_of(file);
            const std::string list = (*it)[2].str();
            for (std::sregex_iterator s(list.begin(), list.end(), section); s != end; ++s) {
                ++sections;
                if (!cache[file].count((*s)[1].str())) {
                    bad << where(l) << file << " has no section " << (*s)[1].str() << "\n";
                }
            }
        }
    }
    EXPECT_EQ(bad.str(), "");
    // The sources carry ~100 such citations; far fewer means the pattern stopped matching.
    EXPECT_GT(citations, 80);
    EXPECT_GT(sections, 60);
}

TEST(RepoHygiene, SectionPatternRecognisesHeadings) {
    // The checker itself: a known citation resolves, a made-up one does not.
    const auto em = headings_of("docs/error-model.md");
    EXPECT_TRUE(em.count("2.5"));
    EXPECT_TRUE(em.count("7"));
    EXPECT_FALSE(em.count("2.99"));
    const auto ipm = headings_of("docs/ipm-yaml.md");
    EXPECT_TRUE(ipm.count("10.1"));
    EXPECT_TRUE(ipm.count("11"));
}
