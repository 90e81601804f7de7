// The one CSV tokenizer behind every text reader (survey CSV, inclinometer logs, sensor logs,
// COMPASS .IPM): lines read through one large buffer (no per-line or per-field allocation;
// fields are views into the buffer), 64-bit line numbers, a line-length cap with a clear error
// (a newline-free stream such as /dev/zero is never buffered whole), and fast number parsing.
//
// Rules shared by all readers (docs/cli.md "Survey CSV (input)"):
//   - a line ends at '\n'; one '\r' before it is dropped; a UTF-8 byte order mark at the start
//     of the first line is dropped;
//   - fields are separated by ',' (';' or tab when the header has no ',': detect_delimiter);
//   - a delimiter between double quotes does not split; the quotes are not part of the value;
//   - columns in messages are 1-based byte columns of the line as written.
#pragma once

#include "eou/error.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace eou::io {

// Longest line a reader accepts (bytes, without the newline).
inline constexpr std::size_t kMaxLineBytes = 16u * 1024u * 1024u;

// Reads lines from a stream or a file through one buffer (1 MiB, grown up to the line cap).
class LineReader {
public:
    // From a stream (stdin, a string stream, an open file); the stream is read in large blocks,
    // so nothing else may read it meanwhile.
    LineReader(std::istream &in, std::string name, std::size_t max_line = kMaxLineBytes);
    // From a file opened by path with read(2) (no iostream layer). Throws InputError
    // "cannot open ..." with `open_error` as the message when the file cannot be opened.
    // From a function that reads some bytes: it stores up to n bytes at dst and returns how
    // many (fewer than n whenever that is all there is, at least 1 unless the input has ended),
    // 0 at the end. A line is returned as soon as its newline has been read, so a reader fed
    // line by line (a pipe, a growing file) sees each line when it is complete.
    using ReadSome = std::function<std::size_t(char *dst, std::size_t n)>;
    LineReader(ReadSome read_some, std::string name, std::size_t max_line = kMaxLineBytes);
    static std::unique_ptr<LineReader> open(const std::string &path,
                                            const std::string &open_error = "cannot open the file",
                                            std::size_t max_line = kMaxLineBytes);
    ~LineReader();
    LineReader(const LineReader &) = delete;
    LineReader &operator=(const LineReader &) = delete;

    // The next line (no '\n', no trailing '\r', no BOM on line 1), valid until the next call;
    // false at the end of the input. Throws InputError at `name:line:1` for a line longer than
    // the cap.
    bool next(std::string_view &line);
    // True when next() can return a line without reading more input (its newline is buffered,
    // or the input has ended with bytes left).
    bool has_line() const;
    // 1-based number of the line last returned (0 before the first).
    std::int64_t line_number() const { return line_no_; }
    // True when the file opened by path reported a read error. A stream's errors (its buffer
    // is read directly) and a read function's cannot be told from their end here.
    bool bad() const { return bad_; }
    // Raw bytes after the last line returned (the buffered ones first, then from the input), for
    // a reader that splits the rest into lines itself: up to n bytes at dst, 0 at the end. Lines
    // that next() returns afterwards start after them; line_number() does not count them.
    std::size_t read_raw(char *dst, std::size_t n);
    // Bytes of the input consumed so far (for progress).
    std::uint64_t bytes_read() const { return total_read_; }
    const std::string &name() const { return name_; }
    std::size_t max_line() const { return max_line_; }

private:
    LineReader(std::string name, std::size_t max_line);
    std::size_t fill(char *dst, std::size_t n);

    std::istream *in_ = nullptr;
    ReadSome read_some_;
    int fd_ = -1;
    std::string name_;
    std::size_t max_line_;
    std::unique_ptr<char[]> buf_;
    std::size_t cap_ = 0, pos_ = 0, scan_ = 0, end_ = 0;
    std::uint64_t total_read_ = 0;
    std::int64_t line_no_ = 0;
    bool eof_ = false, bad_ = false;
};

// The error for a line longer than `cap` bytes (at name:line:1), as LineReader::next throws it.
InputError line_too_long(const std::string &name, std::int64_t line, std::size_t cap);

// The size in bytes of a regular file, for sizing a reader's arrays; 0 when it is not one (a
// pipe, a device) or cannot be stat'ed.
std::uint64_t regular_file_size(const std::string &path);

// The bytes from a stream's position to its end when it can tell (a file or a string stream;
// not a pipe or a terminal), 0 otherwise, for the same use. The position is left where it was;
// a stream that cannot be put back there is an InputError at `name`.
std::uint64_t remaining_stream_bytes(std::istream &in, const std::string &name);

// A line number for SourceLocation (which holds an int): clamped, never wrapped.
int location_line(std::int64_t line);

// One field of a line: the raw text between delimiters (quotes and blanks included) and the
// 1-based column of its first byte.
struct CsvField {
    std::string_view text;
    int column = 1;
};

// ',' unless the header line has none and has ';' (then ';') or a tab (then tab).
char detect_delimiter(std::string_view header);

// Splits `line` at `delim` outside double quotes into `out` (cleared; reuse it across lines).
void split_fields(std::string_view line, char delim, std::vector<CsvField> &out);

// Blanks (space, tab, '\r', '\n', '\v', '\f') removed at both ends.
std::string_view trim_view(std::string_view s);

inline bool csv_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// A field's value: blanks and double quotes removed at both ends ("  \"1.5\" " -> 1.5);
// `column` is advanced past what was removed at the front.
inline CsvField unquote(CsvField f) {
    std::string_view t = f.text;
    while (!t.empty() && (csv_blank(t.front()) || t.front() == '"')) {
        t.remove_prefix(1);
        ++f.column;
    }
    while (!t.empty() && (csv_blank(t.back()) || t.back() == '"'))
        t.remove_suffix(1);
    f.text = t;
    return f;
}

// A field as the user meant it, for names and messages: every double quote removed, trimmed.
std::string field_text(std::string_view f);

// The whole of `s` as a double: an optional leading '+', decimal or "nan"/"inf" spellings
// (callers decide whether those are allowed); false when it is not a number or out of the double
// range. Same acceptance and values as std::from_chars (fast_float underneath, measured faster).
bool parse_number(std::string_view s, double &v);

// The number at the start of [first, last) (an optional '+', then what parse_number accepts);
// returns the end of the number, or nullptr when no number starts there. For readers that find
// the end of a field by parsing it.
const char *parse_number_prefix(const char *first, const char *last, double &v);

} // namespace eou::io
