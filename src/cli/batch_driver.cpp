// `eou batch` driver: files, threads and output staging around the library's in-memory
// workflow (eou/batch.hpp); see batch_driver.hpp.
#include "cli/batch_driver.hpp"

#include "eou/io/atomic_file.hpp"
#include "eou/io/station_table.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/text.hpp"
#include "eou/io/table.hpp"
#include "cli/parallel.hpp"

#include <glob.h>

#include <algorithm>
#include <cstdint>
#include <cctype>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace fs = std::filesystem;

namespace eou::cli {

namespace {

bool log_extension(const fs::path &p) {
    std::string e = p.extension().string();
    for (char &c : e)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e == ".csv" || e == ".txt" || e == ".log" || e == ".dat";
}

std::string error_text(const std::exception &e, const std::string &file) {
    if (auto *ie = dynamic_cast<const InputError *>(&e)) {
        std::string loc = format_location(ie->where());
        return (loc.empty() ? file : loc) + ": " + ie->message();
    }
    if (auto *ies = dynamic_cast<const InputErrors *>(&e)) {
        const auto &v = ies->errors();
        if (v.empty())
            return file + ": " + e.what();
        std::string s = format_location(v.front().where()) + ": " + v.front().message();
        if (v.size() > 1)
            s += " (and " + std::to_string(v.size() - 1) + " more errors)";
        return s;
    }
    // Under the CLI's memory limit one oversized log fails alone; the others go on.
    if (dynamic_cast<const std::bad_alloc *>(&e) || dynamic_cast<const std::length_error *>(&e))
        return file + ": out of memory: the log is too large to hold in memory; split it into "
                      "shorter logs";
    return file + ": " + e.what();
}

struct Group {
    std::string hole;
    std::vector<std::string> files; // sorted by date, then file name (time order for fusion)
    std::string head_error;         // when the header pass already failed
    std::string file_name;          // output base name (hole_output_names), readable groups
};

} // namespace

std::string hole_file_name(const std::string &hole) {
    std::string s;
    for (char c : hole)
        s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')
                 ? c
                 : '_';
    if (s.empty() || s[0] == '.')
        s = "_" + s;
    return s;
}

namespace {

// FNV-1a, 64 bit: a stable digest of a hole ID for shortened file names.
std::string hash_hex(const std::string &s) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out(16, '0');
    for (int i = 15; i >= 0; --i, h >>= 4)
        out[static_cast<std::size_t>(i)] = kHex[h & 0xf];
    return out;
}

} // namespace

std::string bounded_hole_file_name(const std::string &hole) {
    std::string s = hole_file_name(hole);
    if (s.size() > kMaxHoleFileName)
        s = s.substr(0, kMaxHoleFileName - 17) + "-" + hash_hex(hole);
    return s;
}

std::vector<std::string> hole_output_names(const std::vector<std::string> &holes) {
    std::map<std::string, std::size_t> natural_count;
    std::vector<std::string> natural(holes.size());
    for (std::size_t i = 0; i < holes.size(); ++i)
        ++natural_count[natural[i] = bounded_hole_file_name(holes[i])];
    std::set<std::string> used{"summary"}; // summary.csv / summary.md are the batch's own
    for (const auto &[name, n] : natural_count)
        if (n == 1)
            used.insert(name);
    std::set<std::string> claimed; // colliding names already given to their first hole
    std::vector<std::string> out(holes.size());
    for (std::size_t i = 0; i < holes.size(); ++i) {
        const std::string &n = natural[i];
        if (n != "summary" && natural_count[n] == 1) {
            out[i] = n;
            continue;
        }
        if (n != "summary" && claimed.insert(n).second) {
            used.insert(n);
            out[i] = n;
            continue;
        }
        for (std::size_t k = 2;; ++k) {
            const std::string c = n + "-" + std::to_string(k);
            if (used.insert(c).second) {
                out[i] = c;
                break;
            }
        }
    }
    return out;
}

std::vector<std::string> collect_inputs(const std::vector<std::string> &inputs,
                                        const std::string &exclude_dir,
                                        std::vector<std::string> *skipped) {
    auto written_by_eou = [](const fs::path &p) {
        std::ifstream f(p);
        std::string line;
        while (std::getline(f, line))
            if (!io::trim_view(line).empty())
                return io::eou_table_command(line).has_value();
        return false;
    };
    std::vector<std::string> files;
    std::error_code ec;
    const fs::path excl = exclude_dir.empty() ? fs::path() : fs::weakly_canonical(exclude_dir, ec);
    auto excluded = [&](const fs::path &p) {
        if (excl.empty())
            return false;
        const fs::path c = fs::weakly_canonical(p, ec);
        auto [a, b] = std::mismatch(excl.begin(), excl.end(), c.begin(), c.end());
        return a == excl.end();
    };
    auto add_path = [&](const std::string &p) -> bool {
        std::error_code e2;
        if (fs::is_directory(p, e2)) {
            for (auto it = fs::recursive_directory_iterator(
                     p, fs::directory_options::skip_permission_denied, e2);
                 it != fs::recursive_directory_iterator(); it.increment(e2)) {
                if (e2)
                    break;
                if (it->is_regular_file(e2) && log_extension(it->path()) && !excluded(it->path())) {
                    if (written_by_eou(it->path())) {
                        if (skipped)
                            skipped->push_back(it->path().lexically_normal().string());
                        continue;
                    }
                    files.push_back(it->path().lexically_normal().string());
                }
            }
            return true;
        }
        if (fs::exists(p, e2)) {
            files.push_back(fs::path(p).lexically_normal().string());
            return true;
        }
        return false;
    };
    for (const auto &in : inputs) {
        if (add_path(in))
            continue;
        glob_t g{};
        bool any = false;
        if (in.find_first_of("*?[") != std::string::npos &&
            ::glob(in.c_str(), 0, nullptr, &g) == 0) {
            for (std::size_t i = 0; i < g.gl_pathc; ++i)
                any |= add_path(g.gl_pathv[i]);
        }
        globfree(&g);
        if (!any)
            throw InputError({in, 0, 0, ""},
                             "no such file or directory, and no file matches it as a glob");
    }
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    return files;
}

namespace {

// One output file: staged in o.outputs when the caller collects them, else committed now.
template <class Body>
void write_output(const BatchDriverOptions &o, const std::string &path, Body &&body) {
    std::ostringstream unused; // AtomicFile's stdout fallback; paths here are never "-"
    auto f = std::make_unique<io::AtomicFile>(path, unused);
    body(f->stream());
    if (o.outputs)
        o.outputs->add(std::move(f));
    else
        f->commit();
}

void write_hole_table(const BatchDriverOptions &o, const HoleRun &hr,
                      const std::string &file_name) {
    const HoleSummary &h = hr.summary;
    std::vector<std::string> header = hr.header;
    if (file_name != hole_file_name(h.hole))
        header.push_back("output: " + file_name + ".csv (hole '" + h.hole + "' as a file name is " +
                         hole_file_name(h.hole).substr(0, 60) +
                         (hole_file_name(h.hole).size() > 60 ? "..." : "") +
                         ", shortened or shared with another hole)");
    const WellResult &t = hr.table;
    const std::vector<std::string> &flags = hr.flags;
    std::vector<std::string> columns = io::station_columns(false);
    columns.push_back("flags");
    auto write = [&](std::ostream &out, io::Format f, const std::string &title) {
        io::TableWriter::Options wo;
        wo.title = title;
        io::TableWriter w(out, f, header, columns, wo);
        for (std::size_t s = 0; s < t.rows.size(); ++s) {
            w.begin_row();
            io::write_station_cells(w, t.rows[s], 1.0, false);
            w.text(s < flags.size() ? flags[s] : std::string());
            w.end_row();
        }
        w.finish();
    };
    const std::string base = (fs::path(o.out_dir) / file_name).string();
    write_output(o, base + ".csv", [&](std::ostream &out) { write(out, io::Format::Csv, ""); });
    if (o.markdown)
        write_output(o, base + ".md", [&](std::ostream &out) {
            write(out, io::Format::Markdown, "Hole " + h.hole);
        });
}

// One hole: its files read, the library's process_hole, its table written; an unreadable or
// failing hole is an error row.
HoleSummary process_group(const Group &g, const ToolModel &model, const BatchDriverOptions &o) {
    if (!g.head_error.empty()) {
        HoleSummary h;
        h.hole = g.hole;
        for (std::size_t i = 0; i < g.files.size(); ++i)
            h.files += (i ? ";" : "") + g.files[i];
        h.logs = g.files.size();
        h.error = g.head_error;
        h.verdict = "error";
        return h;
    }
    std::string current = g.files.front();
    try {
        std::vector<io::InclinometerLog> logs;
        for (const auto &f : g.files) {
            current = f;
            logs.push_back(io::read_inclinometer_log_file(f, o.batch.read));
        }
        current = g.files.front();
        HoleRun hr = process_hole(g.hole, g.files, std::move(logs), model, o.batch);
        write_hole_table(o, hr, g.file_name);
        return hr.summary;
    } catch (const OutputError &) {
        throw; // the disk, not this hole: stop the batch
    } catch (const std::exception &e) {
        HoleSummary h;
        h.hole = g.hole;
        for (std::size_t i = 0; i < g.files.size(); ++i)
            h.files += (i ? ";" : "") + g.files[i];
        h.logs = g.files.size();
        h.error = error_text(e, current);
        h.verdict = "error";
        return h;
    }
}

} // namespace

BatchResult run_batch(const std::vector<std::string> &files, const ToolModel &model,
                      const BatchDriverOptions &o,
                      const std::function<void(std::size_t, std::size_t)> &progress) {
    unsigned jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
    // A log that cannot be read (std::bad_alloc included) is its own error row; what escapes
    // a task (out of memory while reporting an error) reaches the caller, never terminate().
    auto parallel = [&](std::size_t n, const std::function<void(std::size_t)> &work) {
        parallel_for(n, jobs, work);
    };
    // Pass 1: hole ID and date of every file (headers only).
    std::vector<io::LogHead> heads(files.size());
    std::vector<std::string> head_err(files.size());
    parallel(files.size(), [&](std::size_t i) {
        try {
            heads[i] = io::read_log_head(files[i]);
        } catch (const std::exception &e) {
            heads[i].hole = fs::path(files[i]).stem().string();
            head_err[i] = error_text(e, files[i]);
        }
    });
    std::map<std::string, std::vector<std::size_t>> by_hole;
    for (std::size_t i = 0; i < files.size(); ++i)
        by_hole[heads[i].hole].push_back(i);
    std::vector<Group> groups;
    for (auto &[hole, idx] : by_hole) {
        std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
            return heads[a].date != heads[b].date ? heads[a].date < heads[b].date
                                                  : files[a] < files[b];
        });
        // An unreadable file is its own row; the readable logs of the hole still go together.
        Group g{hole, {}, "", ""};
        for (std::size_t i : idx) {
            if (!head_err[i].empty())
                groups.push_back({hole, {files[i]}, head_err[i], ""});
            else
                g.files.push_back(files[i]);
        }
        if (!g.files.empty())
            groups.push_back(std::move(g));
    }
    std::stable_sort(groups.begin(), groups.end(), [](const Group &a, const Group &b) {
        return a.hole != b.hole ? a.hole < b.hole : a.files < b.files;
    });
    // Output names in hole order: IDs that give the same file name ("X/1", "X_1", "X 1") get
    // "-2", "-3", ... after the first, so no table overwrites another, whatever --jobs is.
    {
        std::vector<std::size_t> readable;
        std::vector<std::string> holes;
        for (std::size_t i = 0; i < groups.size(); ++i)
            if (groups[i].head_error.empty()) {
                readable.push_back(i);
                holes.push_back(groups[i].hole);
            }
        const std::vector<std::string> names = hole_output_names(holes);
        for (std::size_t k = 0; k < readable.size(); ++k)
            groups[readable[k]].file_name = names[k];
    }
    // Pass 2: one hole per task; results land in their slot, so the order never depends on --jobs.
    BatchResult res;
    res.holes.resize(groups.size());
    std::mutex mu;
    std::size_t done = 0;
    parallel(groups.size(), [&](std::size_t i) {
        res.holes[i] = process_group(groups[i], model, o);
        if (progress) {
            std::lock_guard<std::mutex> lock(mu);
            progress(++done, groups.size());
        }
    });
    for (const auto &h : res.holes) {
        if (!h.error.empty())
            ++res.unreadable;
        else if (h.verdict == "FAIL")
            ++res.failed;
    }
    return res;
}

void write_batch_summary(const BatchResult &r, const BatchDriverOptions &o) {
    io::Table t = batch_summary_table(r, o.batch);
    const std::string base = (fs::path(o.out_dir) / "summary").string();
    write_output(o, base + ".csv",
                 [&](std::ostream &out) { io::write_table(out, t, io::Format::Csv); });
    write_output(o, base + ".md",
                 [&](std::ostream &out) { io::write_table(out, t, io::Format::Markdown); });
}

} // namespace eou::cli
