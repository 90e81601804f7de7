// `eou batch` driver (CLI side of eou/batch.hpp): finds the log files, reads their headers and
// groups them by hole, runs one hole per thread through the library's process_hole, writes
// DIR/<hole>.csv (and .md) and the summary, staged in an AtomicFileSet so that the whole batch
// appears at once. Memory holds one hole per worker plus the summary rows.
#pragma once

#include "eou/batch.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace eou::io {
class AtomicFileSet;
}

namespace eou::cli {

struct BatchDriverOptions {
    BatchOptions batch;
    unsigned jobs = 0; // 0 = all cores
    std::string out_dir = ".";
    bool markdown = false;
    // When set, every output file is finished into this set instead of being committed at once,
    // so the caller can make the whole batch appear together (or, interrupted, not at all).
    io::AtomicFileSet* outputs = nullptr;
};

// Files from paths, directories (recursive; *.csv, *.txt, *.log, *.dat) and globs; sorted,
// unique. Files under `exclude_dir` (the output folder) are skipped, and so are files found in a
// directory that eou wrote (first line "# eou VERSION COMMAND": an earlier batch's per-hole
// tables and summary, run output); those are listed in `skipped` when given. Named files and
// glob matches are always kept. Throws InputError for a path that does not exist and matches
// nothing.
std::vector<std::string> collect_inputs(const std::vector<std::string>& inputs,
                                        const std::string& exclude_dir = "",
                                        std::vector<std::string>* skipped = nullptr);

// Runs the batch over `files`; writes DIR/<hole>.csv (and .md) and returns the summary rows.
// `progress(done, total)` is called from worker threads under a lock. An unreadable log is a
// row of the summary; an output that cannot be written (OutputError: disk full, ...) stops the
// batch and is rethrown.
BatchResult run_batch(const std::vector<std::string>& files, const ToolModel& model,
                      const BatchDriverOptions& options,
                      const std::function<void(std::size_t, std::size_t)>& progress = {});

// DIR/summary.csv and DIR/summary.md.
void write_batch_summary(const BatchResult& result, const BatchDriverOptions& options);

// File-name-safe hole ID ("A/12 b" -> "A_12_b").
std::string hole_file_name(const std::string& hole);

// Output base names stay within this many bytes (with ".csv" and the temporary's suffix well
// inside NAME_MAX, 255).
inline constexpr std::size_t kMaxHoleFileName = 200;

// hole_file_name, cut to kMaxHoleFileName bytes when longer: the first 183 bytes, '-' and 16
// hex digits of a hash (FNV-1a 64) of the whole ID, so long IDs stay distinct and stable.
std::string bounded_hole_file_name(const std::string& hole);

// One distinct output base name per hole of `holes` (sorted, as the batch orders them):
// bounded_hole_file_name, and for IDs giving the same name, the first keeps it and the others
// get "-2", "-3", ... (never "summary", the batch's own table).
std::vector<std::string> hole_output_names(const std::vector<std::string>& holes);

} // namespace eou::cli
