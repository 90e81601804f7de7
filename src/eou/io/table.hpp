// Tabular output shared by every subcommand: CSV (with '# ' header comments), Markdown and
// JSON, from one writer. TableWriter streams row by row (`eou run` writes millions of rows in
// constant memory); write_table writes a Table held in memory through it.
//   CSV:      "# comment" lines, the column line, rows; cells with , " or newline quoted.
//   Markdown: "## title", "- comment" lines, a table with `|---|` under the column line.
//   JSON:     {"title"?, "meta": [comments], "columns": [...], "rows": [{column: value}, ...]},
//             two-space indentation; numbers rounded to the table's digits, empty cells null.
// A streamed table whose counts are known only at the end closes with trailing comments
// (TableWriter::finish(trailer)): CSV "# " lines after the rows, Markdown "- " lines after a
// blank line, JSON "summary": [...] after "rows".
// Numbers are written with a fixed number of significant digits (locale-independent,
// deterministic).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace eou::io {

enum class Format { Csv, Markdown, Json };

// "csv", "md"/"markdown", "json"; throws eou::Error otherwise.
Format parse_format(std::string_view name);

// A comma-separated list ("md, north,east"): the trimmed names, empty ones dropped.
std::vector<std::string> split_list(std::string_view text);

using Cell = std::variant<std::monostate, double, std::int64_t, std::string>;

struct Table {
    std::string title;                  // Markdown heading / JSON "title" (optional)
    std::vector<std::string> comments;  // header lines: CSV "# ...", Markdown lines, JSON "meta"
    std::vector<std::string> columns;
    std::vector<std::vector<Cell>> rows;
    int significant_digits = 10;
};

// Throws NumericError naming the column and row of a NaN/Inf number before anything is written.
void write_table(std::ostream& out, const Table& table, Format format);

class TableWriter {
public:
    struct Options {
        std::string title;
        int significant_digits = 10;
        // Throw NumericError naming the column on a NaN/Inf number: no output carries one
        // (README "Reliability"). Off only for tables that announce non-finite cells
        // themselves (written as nan/inf in CSV/Markdown and null in JSON).
        bool reject_non_finite = true;
        // Output only these columns, in this order (--columns): names of `columns` (case-
        // insensitive) or aliases of `aliases`. Callers still write every cell of a row; the
        // writer keeps the selected ones. Empty: every column. Unknown names throw eou::Error
        // listing the columns.
        std::vector<std::string> select;
        // alias -> one or more column names ("n" -> {"north"}, "cov" -> the six cov_*).
        std::vector<std::pair<std::string, std::vector<std::string>>> aliases;
    };
    // Writes the header (title, comments, columns) into the buffer.
    TableWriter(std::ostream& out, Format format, const std::vector<std::string>& comments,
                std::vector<std::string> columns, Options options);
    TableWriter(std::ostream& out, Format format, const std::vector<std::string>& comments,
                std::vector<std::string> columns)
        : TableWriter(out, format, comments, std::move(columns), Options{}) {}

    void begin_row();
    void number(double v);
    // n number cells at once: the same bytes as n calls of number(), fewer appends (the hot
    // path of long tables).
    void numbers(const double* v, std::size_t n);
    // A number formatted once for cells that repeat it (the md of each of a station's per-term
    // rows): number(format(v)) writes the bytes of number(v), in this writer and its parts.
    struct Formatted {
        double value = 0;
        std::uint8_t size = 0; // bytes of `text`; 0: number(value) at each use
        char text[48]; // format_number's room
    };
    Formatted format(double v) const;
    void number(const Formatted& f);
    void integer(std::int64_t v);
    void text(const std::string& s);
    void empty(); // an empty cell (JSON null)
    void cell(const Cell& c);
    void end_row();
    void row(const std::vector<Cell>& cells);
    // Closes the document and flushes; no row may follow.
    void finish();
    // The same, with trailing comment lines after the rows (one marked line each, escaped as
    // the header comments are; JSON: a "summary" array after "rows").
    void finish(const std::vector<std::string>& trailer);
    // Writes the header and the rows completed so far (not a row begun and not ended) to the
    // stream and flushes it (a followed run, row by row).
    void flush_rows();

    // A writer of rows only, formatting exactly as this one (format, columns, selection,
    // digits, non-finite policy) into its own buffer: the rows of one long table can be
    // formatted on several threads, each into its own part, and appended in order. A part never
    // writes to the stream, and has no header; finish() and flush_rows() are not for parts.
    TableWriter part() const;
    // Appends the whole rows of `part` (made by part()) after this writer's rows and empties
    // `part` for reuse (a row begun in it and not ended is dropped). The stream receives the
    // same bytes at the same points as if the rows had been written here one by one.
    void append(TableWriter& part);

private:
    void start_cell();
    void raw_cell(std::string_view text, bool quote_csv);
    void flush();

    std::ostream& out_;
    Format format_;
    std::vector<std::string> columns_;   // every column the caller writes
    std::vector<std::size_t> pick_;      // selected columns (indices into columns_), in order
    std::vector<std::string> slots_;     // with a selection: the rendered cells of the row
    std::size_t out_columns_ = 0;        // columns written
    std::vector<std::string> json_keys_; // "\n      \"column\": "
    Options options_;
    std::string buf_, scratch_;
    std::size_t field_ = 0, rows_ = 0;
    std::size_t complete_ = 0; // bytes of buf_ that are the header and whole rows
    bool part_ = false;                // made by part(): never flushed
    std::vector<std::size_t> row_ends_; // a part's row boundaries in buf_ (for append)
};

// `s` with control characters (C0 except tab, and DEL) written visibly as \n, \r, \xHH: one
// line whatever it holds. Every message that echoes user text (file names, keys, names) goes
// through it, as the table headers do, so a file named "a\nb.yaml" cannot forge a line.
std::string line_safe(std::string_view s);

// Appends a double with `digits` significant digits (shortest form within that precision).
// Non-finite values are written as "nan"/"inf" -- callers must have announced them.
void append_number(std::string& out, double value, int digits);

// The same number as a new string (messages and headers; the hot paths append).
inline std::string number_text(double value, int digits = 10) {
    std::string s;
    append_number(s, value, digits);
    return s;
}

} // namespace eou::io
