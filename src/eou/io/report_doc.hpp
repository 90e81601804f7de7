// Rendering of the `eou report` document (src/eou/report.cpp computes its content): headings,
// paragraphs, lists, tables and SVG plots, as one self-contained HTML file (inline SVG and CSS,
// A4 print rules) or Markdown with one SVG file per plot.
#pragma once

#include "eou/svg_plot.hpp"

#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace eou::io {

struct ReportDocFile {
    std::string name; // file name relative to the report's folder
    std::string content;
};

std::string html_escape(const std::string &s);
std::string markdown_cell(const std::string &s);

// Emits the same document as HTML or Markdown (+ SVG files).
class ReportDoc {
public:
    ReportDoc(bool html, std::string stem) : html_(html), stem_(std::move(stem)) {}

    void heading(int level, const std::string &text, const std::string &id = "") {
        if (html_)
            body_ += "<h" + std::to_string(level) + (id.empty() ? "" : " id=\"" + id + "\"") + ">" +
                     html_escape(text) + "</h" + std::to_string(level) + ">\n";
        else
            body_ += "\n" + std::string(static_cast<std::size_t>(level), '#') + " " + text + "\n\n";
    }
    void para(const std::string &text, const std::string &cls = "") {
        if (html_)
            body_ += "<p" + (cls.empty() ? std::string() : " class=\"" + cls + "\"") + ">" +
                     html_escape(text) + "</p>\n";
        else
            body_ += text + "\n\n";
    }
    void list(const std::vector<std::string> &items) {
        if (html_) {
            body_ += "<ul>\n";
            for (const auto &i : items)
                body_ += "<li>" + html_escape(i) + "</li>\n";
            body_ += "</ul>\n";
        } else {
            for (const auto &i : items)
                body_ += "- " + i + "\n";
            body_ += "\n";
        }
    }
    // numeric[i]: right-align column i.
    void table(const std::vector<std::string> &head,
               const std::vector<std::vector<std::string>> &rows, const std::string &caption = "",
               const std::string &cls = "") {
        if (html_) {
            body_ += "<table" + (cls.empty() ? std::string() : " class=\"" + cls + "\"") + ">\n";
            if (!caption.empty())
                body_ += "<caption>" + html_escape(caption) + "</caption>\n";
            body_ += "<thead><tr>";
            for (const auto &h : head)
                body_ += "<th>" + html_escape(h) + "</th>";
            body_ += "</tr></thead>\n<tbody>\n";
            for (const auto &r : rows) {
                body_ += "<tr>";
                for (const auto &c : r)
                    body_ += "<td>" + html_escape(c) + "</td>";
                body_ += "</tr>\n";
            }
            body_ += "</tbody>\n</table>\n";
        } else {
            if (!caption.empty())
                body_ += "*" + caption + "*\n\n";
            body_ += "|";
            for (const auto &h : head)
                body_ += " " + markdown_cell(h) + " |";
            body_ += "\n|";
            for (std::size_t i = 0; i < head.size(); ++i)
                body_ += "---|";
            body_ += "\n";
            for (const auto &r : rows) {
                body_ += "|";
                for (const auto &c : r) { // appended piecewise: GCC 12 warns (-Wrestrict)
                    body_ += ' ';         // on " " + std::string inlined here
                    body_ += markdown_cell(c);
                    body_ += " |";
                }
                body_ += "\n";
            }
            body_ += "\n";
        }
    }
    void plot(svg::Plot p, const std::string &caption) {
        ++plots_;
        p.clip_id = "clip" + std::to_string(plots_);
        std::ostringstream os;
        if (html_) {
            p.xmlns = false;
            svg::write_svg(os, p);
            body_ += "<figure>\n" + os.str() + "<figcaption>Figure " + std::to_string(plots_) +
                     ". " + html_escape(caption) + "</figcaption>\n</figure>\n";
        } else {
            svg::write_svg(os, p);
            const std::string name = stem_ + "-" + std::to_string(plots_) + ".svg";
            svgs_.push_back({name, os.str()});
            body_ += "![Figure " + std::to_string(plots_) + ". " + caption + "](" + name +
                     ")\n\n*Figure " + std::to_string(plots_) + ". " + caption + "*\n\n";
        }
    }
    void raw_html(const std::string &s) {
        if (html_)
            body_ += s;
    }

    std::vector<ReportDocFile> finish(const std::string &title) {
        std::vector<ReportDocFile> files;
        if (html_) {
            std::string h =
                "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
                "<title>" +
                html_escape(title) + "</title>\n<style>\n" + css() + "</style>\n</head>\n<body>\n" + body_ +
                "</body>\n</html>\n";
            files.push_back({stem_ + ".html", std::move(h)});
        } else {
            files.push_back({stem_ + ".md", body_.substr(body_.find_first_not_of('\n'))});
            for (auto &s : svgs_)
                files.push_back(std::move(s));
        }
        return files;
    }

private:
    static std::string css() {
        return "@page { size: A4; margin: 14mm 12mm; }\n"
               "body { font-family: \"DejaVu Sans\", Arial, sans-serif; font-size: 10pt; "
               "color: #111; max-width: 190mm; margin: 0 auto; padding: 6mm; }\n"
               "h1 { font-size: 17pt; border-bottom: 2px solid #333; padding-bottom: 2mm; }\n"
               "h2 { font-size: 13pt; margin-top: 8mm; border-bottom: 1px solid #999; "
               "page-break-after: avoid; }\n"
               "h3 { font-size: 11pt; page-break-after: avoid; }\n"
               "table { border-collapse: collapse; margin: 2mm 0 4mm; font-size: 8.5pt; }\n"
               "th, td { border: 1px solid #bbb; padding: 1px 5px; text-align: right; }\n"
               "th { background: #eee; }\n"
               "td:first-child, th:first-child { text-align: left; }\n"
               "table.text td { text-align: left; }\n"
               "caption { text-align: left; font-weight: bold; padding: 1mm 0; }\n"
               "thead { display: table-header-group; }\n"
               "tr { page-break-inside: avoid; }\n"
               "figure { margin: 3mm 0; page-break-inside: avoid; }\n"
               "figure svg { max-width: 100%; height: auto; }\n"
               "figcaption { font-size: 9pt; color: #333; }\n"
               ".pass { color: #1a7f1a; font-weight: bold; }\n"
               ".fail { color: #b00; font-weight: bold; }\n"
               ".note { font-size: 9pt; color: #444; }\n"
               "@media print { body { padding: 0; } h2 { page-break-before: auto; } "
               "h2[id^=\"hole\"] { page-break-before: always; } }\n";
    }

    bool html_;
    std::string stem_;
    std::string body_;
    std::vector<ReportDocFile> svgs_;
    int plots_ = 0;
};

} // namespace eou::io
