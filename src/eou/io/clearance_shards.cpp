// Merge of `eou clearance --shard I/N` outputs (docs/clearance.md §8).
#include "eou/io/clearance_shards.hpp"

#include "eou/error.hpp"
#include "eou/io/csv_tokenizer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

namespace eou::io {

namespace {

struct ShardNote {
    std::size_t i = 0, n = 0, first = 0, last = 0, total = 0; // offsets first..last of total
};

bool read_size(std::string_view &s, std::size_t &v, char stop) {
    const auto end = s.find(stop);
    if (end == std::string_view::npos || end == 0)
        return false;
    const std::string_view d = s.substr(0, end);
    if (d[0] < '0' || d[0] > '9')
        return false;
    const auto [p, ec] = std::from_chars(d.data(), d.data() + d.size(), v);
    if (ec != std::errc() || p != d.data() + d.size())
        return false;
    s.remove_prefix(end + 1);
    return true;
}

// "shard I/N: offsets A-B of M" (as cmd_clearance writes it).
std::optional<ShardNote> parse_shard_note(std::string_view s) {
    constexpr std::string_view kHead = "shard ";
    if (s.substr(0, kHead.size()) != kHead)
        return std::nullopt;
    s.remove_prefix(kHead.size());
    ShardNote n;
    if (!read_size(s, n.i, '/') || !read_size(s, n.n, ':'))
        return std::nullopt;
    constexpr std::string_view kMid = " offsets ";
    if (s.substr(0, kMid.size()) != kMid)
        return std::nullopt;
    s.remove_prefix(kMid.size());
    if (!read_size(s, n.first, '-') || !read_size(s, n.last, ' '))
        return std::nullopt;
    constexpr std::string_view kOf = "of ";
    if (s.substr(0, kOf.size()) != kOf)
        return std::nullopt;
    s.remove_prefix(kOf.size());
    std::string tail(s);
    tail += '\n';
    std::string_view t = tail;
    if (!read_size(t, n.total, '\n') || !t.empty())
        return std::nullopt;
    return n;
}

// A CSV cell as written by append_csv: "..." with "" for a quote, or the text itself.
std::string csv_cell(std::string_view f) {
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') {
        std::string out;
        for (std::size_t i = 1; i + 1 < f.size(); ++i) {
            out += f[i];
            if (f[i] == '"' && i + 2 < f.size() && f[i + 1] == '"')
                ++i;
        }
        return out;
    }
    return std::string(f);
}

struct Shard {
    std::string name;
    ShardNote note;
    int note_line = 0;
    std::vector<std::string> common; // header lines other than the shard note and summaries
    std::vector<int> common_line;    // their line numbers
    std::vector<std::string> summaries;
    std::vector<std::string> columns;
    std::vector<std::vector<Cell>> rows;
};

constexpr std::string_view kSummary = "summary: ";

Shard read_shard(const ClearanceShardInput &input) {
    Shard s;
    s.name = input.name;
    LineReader reader(*input.in, input.name);
    std::string_view line;
    std::vector<CsvField> fields;
    bool have_note = false, in_columns = false;
    std::size_t status_col = 0;
    auto where = [&](int column) {
        return SourceLocation{s.name, location_line(reader.line_number()), column, ""};
    };
    while (reader.next(line)) {
        const int lineno = location_line(reader.line_number());
        if (!in_columns) {
            if (line.substr(0, 2) == "# ") {
                const std::string_view c = line.substr(2);
                if (const auto note = parse_shard_note(c)) {
                    if (have_note)
                        throw InputError(where(3), "a second shard line; expected one");
                    have_note = true;
                    s.note = *note;
                    s.note_line = lineno;
                } else if (c.substr(0, kSummary.size()) == kSummary) {
                    s.summaries.emplace_back(c);
                } else {
                    if (!s.summaries.empty())
                        throw InputError(where(3), "header line after the summaries; expected "
                                                   "the column line");
                    s.common.emplace_back(c);
                    s.common_line.push_back(lineno);
                }
                continue;
            }
            split_fields(line, ',', fields);
            for (const auto &f : fields)
                s.columns.push_back(csv_cell(f.text));
            if (s.columns.size() < 3 || s.columns.front() != "offset" ||
                s.columns.back() != "status")
                throw InputError(where(1), "not a clearance table (columns offset, ..., status); "
                                           "expected the CSV output of eou clearance --shard");
            status_col = s.columns.size() - 1;
            in_columns = true;
            continue;
        }
        split_fields(line, ',', fields);
        if (fields.size() != s.columns.size())
            throw InputError(where(1), std::to_string(fields.size()) + " cells; expected " +
                                           std::to_string(s.columns.size()));
        std::vector<Cell> row;
        row.reserve(fields.size());
        for (std::size_t c = 0; c < fields.size(); ++c) {
            if (c == 0 || c == status_col) {
                row.emplace_back(csv_cell(fields[c].text));
                continue;
            }
            double v = 0;
            if (!parse_number(fields[c].text, v) || !std::isfinite(v))
                throw InputError(where(fields[c].column), "\"" + std::string(fields[c].text) +
                                                              "\" in column " + s.columns[c] +
                                                              " is not a finite number");
            row.emplace_back(v);
        }
        s.rows.push_back(std::move(row));
    }
    if (reader.bad())
        throw InputError({s.name, 0, 0, ""}, "read error");
    if (!in_columns)
        throw InputError({s.name, 0, 0, ""},
                         "no column line; expected the CSV output of eou clearance --shard");
    if (!have_note)
        throw InputError({s.name, 0, 0, ""},
                         "no '# shard I/N: offsets A-B of M' line; expected the CSV output of "
                         "eou clearance --shard I/N");
    const ShardNote &n = s.note;
    // The split cmd_clearance makes: offsets ((I-1)M/N, IM/N].
    if (n.i == 0 || n.i > n.n || n.first != (n.i - 1) * n.total / n.n + 1 ||
        n.last != n.i * n.total / n.n)
        throw InputError({s.name, s.note_line, 3, ""},
                         "the shard line does not describe part I of N of the offset list");
    if (s.summaries.size() != n.last + 1 - n.first)
        throw InputError({s.name, 0, 0, ""}, std::to_string(s.summaries.size()) +
                                                 " summary lines; the shard line "
                                                 "announces " +
                                                 std::to_string(n.last + 1 - n.first) + " offsets");
    return s;
}

// The threshold names of the policy line, in increasing order, and the index of "stop".
// "policy: a if SF < x; b if SF < y; ok otherwise; exit 1 if any SF < z".
bool policy_names(const std::string &line, std::vector<std::string> &names, std::size_t &stop) {
    constexpr std::string_view kHead = "policy:", kIf = " if SF < ";
    constexpr std::string_view kTail = " ok otherwise;";
    if (line.rfind(kHead, 0) != 0)
        return false;
    const auto tail = line.find(kTail);
    if (tail == std::string::npos)
        return false;
    std::string_view body = std::string_view(line).substr(kHead.size(), tail - kHead.size());
    names.clear();
    while (!body.empty()) {
        const auto semi = body.find(';');
        if (semi == std::string_view::npos || body[0] != ' ')
            return false;
        const std::string_view item = body.substr(1, semi - 1);
        const auto at = item.rfind(kIf);
        if (at == std::string_view::npos)
            return false;
        names.emplace_back(item.substr(0, at));
        body.remove_prefix(semi + 1);
    }
    const auto it = std::find(names.begin(), names.end(), "stop");
    if (it == names.end())
        return false;
    stop = static_cast<std::size_t>(it - names.begin());
    return true;
}

} // namespace

MergedClearance merge_clearance_shards(const std::vector<ClearanceShardInput> &inputs) {
    if (inputs.empty())
        throw InputError({"merge", 0, 0, ""}, "no shard given; expected the shard files");
    std::vector<Shard> shards;
    shards.reserve(inputs.size());
    for (const auto &in : inputs)
        shards.push_back(read_shard(in));
    const Shard &first = shards.front();
    for (const Shard &s : shards) {
        if (s.note.n != first.note.n || s.note.total != first.note.total)
            throw InputError({s.name, s.note_line, 3, ""},
                             "shard of " + std::to_string(s.note.n) + " parts of " +
                                 std::to_string(s.note.total) + " offsets; " + first.name +
                                 " is one of " + std::to_string(first.note.n) + " parts of " +
                                 std::to_string(first.note.total));
        if (s.columns != first.columns)
            throw InputError({s.name, 0, 0, ""}, "columns differ from those of " + first.name);
        const std::size_t n = std::min(s.common.size(), first.common.size());
        for (std::size_t k = 0; k < n; ++k)
            if (s.common[k] != first.common[k])
                throw InputError({s.name, s.common_line[k], 1, ""},
                                 "header line differs from line " +
                                     std::to_string(first.common_line[k]) + " of " + first.name +
                                     " (same reference, models, options and eou version are "
                                     "expected)");
        if (s.common.size() != first.common.size())
            throw InputError({s.name, 0, 0, ""},
                             "header has " + std::to_string(s.common.size()) +
                                 " lines besides the shard line and summaries; " + first.name +
                                 " has " + std::to_string(first.common.size()));
    }
    std::vector<const Shard *> by_index(first.note.n, nullptr);
    for (const Shard &s : shards) {
        const Shard *&slot = by_index[s.note.i - 1];
        if (slot)
            throw InputError({s.name, s.note_line, 3, ""},
                             "shard " + std::to_string(s.note.i) + "/" + std::to_string(s.note.n) +
                                 " given twice (also " + slot->name + ")");
        slot = &s;
    }
    std::string missing;
    for (std::size_t i = 0; i < by_index.size(); ++i)
        if (!by_index[i])
            missing += (missing.empty() ? "" : ", ") + std::to_string(i + 1) + "/" +
                       std::to_string(first.note.n);
    if (!missing.empty())
        throw InputError({"merge", 0, 0, ""}, "missing shard " + missing);

    std::vector<std::string> names;
    std::size_t stop = 0;
    bool have_policy = false;
    for (const auto &c : first.common)
        if (policy_names(c, names, stop)) {
            have_policy = true;
            break;
        }
    if (!have_policy)
        throw InputError({first.name, 0, 0, ""},
                         "no 'policy:' header line naming a 'stop' threshold");

    MergedClearance m;
    Table &t = m.table;
    t.title = "Clearance (ISCWSA separation rule)";
    t.columns = first.columns;
    t.comments = first.common;
    for (const Shard *s : by_index)
        t.comments.insert(t.comments.end(), s->summaries.begin(), s->summaries.end());
    std::size_t total = 0;
    for (const Shard *s : by_index)
        total += s->rows.size();
    t.rows.reserve(total);
    for (const Shard *s : by_index)
        for (const auto &r : s->rows) {
            const auto &status = std::get<std::string>(r.back());
            const auto it = std::find(names.begin(), names.end(), status);
            if (it != names.end() && static_cast<std::size_t>(it - names.begin()) <= stop)
                m.below_stop = true;
            t.rows.push_back(r);
        }
    return m;
}

} // namespace eou::io
