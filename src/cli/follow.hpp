// Following a survey as it is drilled (`eou run --follow`, docs/cli.md "Following a survey"):
// the survey read as it arrives (a pipe, a terminal, or a growing file read like `tail -f`),
// the live tolerance check with its status column and alerts, and --alert-exec commands started
// without waiting for them. Process and descriptor work lives here, in the CLI; the library
// only reads bytes through io::LineReader::ReadSome and computes rows (run.hpp follow).
#pragma once

#include "cli/app.hpp"
#include "cli/clearance_options.hpp"
#include "cli/well_options.hpp"

#include "eou/clearance.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/station_row.hpp"
#include "eou/tolerance.hpp"

#include <chrono>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <sys/types.h>
#include <vector>

namespace eou::cli {

struct FollowOptions {
    bool follow = false;
    double idle_timeout = 0; // s; 0: wait for input for ever
    std::string on_error;    // "", "stop" or "skip"
    std::vector<std::string> tolerances;
    std::string tolerance_policy = "as-built", metric = "semi-major";
    std::string alert_exec;
    // --offset: live anti-collision (LiveClearance); the rule's options as `eou clearance`.
    std::vector<std::string> offsets;
    std::string offset_model, clearance_policy;
    ClearanceRuleOptions clearance;
    void add(CLI::App &cmd);
};

// The survey's bytes as they arrive. PATH "-": standard input (descriptor 0, or `stdin_stream`
// when that is not std::cin, as in the unit tests); a pipe or terminal ends when it is closed.
// A regular file is followed like `tail -f`: at its end the reader waits for appended bytes
// (inotify, re-checked every 100 ms). With an idle timeout the input ends once no byte has
// arrived for that long. `before_wait` is called each time the reader is about to wait for
// input (the caller flushes its rows there, so every row is out before the next line is awaited).
class FollowInput {
public:
    FollowInput(const std::string &path, std::istream &stdin_stream, double idle_timeout_s);
    ~FollowInput();
    FollowInput(const FollowInput &) = delete;
    FollowInput &operator=(const FollowInput &) = delete;

    std::size_t read_some(char *dst, std::size_t n);
    // True when read_some() would return bytes without waiting.
    bool input_ready() const;
    std::function<void()> before_wait;
    bool timed_out() const { return timed_out_; }
    const std::string &name() const { return name_; }

private:
    // Waits up to `ms` milliseconds (-1: for ever) for input; false when the time ran out.
    bool wait_readable(int ms);
    int remaining_ms() const; // of the idle timeout, -1 without one

    std::string name_;
    std::istream *stream_ = nullptr;
    int fd_ = -1;
    bool own_fd_ = false;
    bool tail_ = false; // a regular file: wait at its end
    int inotify_ = -1;
    double idle_s_ = 0;
    bool timed_out_ = false;
    std::chrono::steady_clock::time_point last_data_;
};

// Where a command writes its table. Not following: io::AtomicFile (a file appears only when
// complete). Following: stdout or a device as usual, but -o FILE is written in place, so the
// rows written before an error or an interrupt stay (docs/cli.md "Following a survey").
class TableOutput {
public:
    TableOutput(const std::string &path, std::ostream &stdout_stream, bool follow);
    ~TableOutput();
    std::ostream &stream() { return *out_; }
    // Flushes, checks every write (OutputError naming the file and the reason) and, for an
    // AtomicFile, renames it into place.
    void commit();
    // After an error while following: what was written reaches the file (no exception).
    void keep_written() noexcept;

private:
    std::string path_;
    std::unique_ptr<io::AtomicFile> atomic_;
    std::unique_ptr<io::FdStreamBuf> direct_buf_;
    std::unique_ptr<std::ostream> direct_;
    std::ostream *out_ = nullptr;
};

// Starts CMD with /bin/sh -c for each alert, without waiting: its stdin is /dev/null, its
// stdout goes to our stderr (never into the row stream), and the alert is in the environment
// (EOU_ALERT_MESSAGE, EOU_ALERT_MD_M, EOU_ALERT_TOLERANCE, EOU_ALERT_LINE). Finished commands
// are reaped at the next alert and by reap(); a failed start is a warning.
class AlertExec {
public:
    AlertExec(std::string command, const Context &ctx) : command_(std::move(command)), ctx_(ctx) {}
    ~AlertExec();
    bool active() const { return !command_.empty(); }
    void run(const std::vector<std::string> &environment);
    void reap();

private:
    std::string command_;
    const Context &ctx_;
    std::vector<pid_t> running_;
};

// --tolerance on a run: each station judged against each limit (tolerance.hpp, the policy of
// `eou batch`/`eou compare`), a status cell per station ("exceeded h=5cm" for every limit
// exceeded there, empty otherwise) and one alert per limit at the first station exceeding it.
class LiveTolerance {
public:
    LiveTolerance(const FollowOptions &o);
    bool active() const { return !tolerances_.empty(); }
    std::vector<std::string> header_lines(const std::string &k_text) const; // K as text

    struct Alert {
        std::string message; // "MD 812.5 m (survey.csv:40): h=5cm exceeded: ..."
        std::string tolerance;
    };
    // Status cell of row r (its k_sigma at the run's K): "exceeded AXIS=LIMIT ..." and/or
    // "outside validity" (r.validity != 0); the first exceedance of each limit and the first
    // station outside validity go to `alerts`.
    std::string status(const StationRow &r, const std::string &source, std::vector<Alert> &alerts);

private:
    std::vector<Tolerance> tolerances_;
    ToleranceRule rule_;
    std::vector<char> alerted_;
    bool alerted_validity_ = false;
};

// --offset on a run (docs/clearance.md §10, docs/cli.md "Following a survey"): each station of
// the run, as it arrives, is a reference point evaluated against every offset exactly as
// `eou clearance --reference SURVEY --offset OFF` evaluates it (OffsetScan: the closest point
// of the offset in 3-D, the offset's covariance there as an inserted station, the ISCWSA
// separation rule with independent wells). Cells per row: sf_<offset> for each offset, then
// min_sf, min_sf_offset, min_sf_offset_md, min_sf_distance, clearance_status. One alert per
// offset and policy level (caution, stop, ...) at the first station whose SF is below it.
class LiveClearance {
public:
    // Loads the offsets as `eou clearance` does (load_clearance_well; every failure is an
    // InputError, before any row). `ref`: the run's survey header (slot and hole_diameter
    // metadata); `run_model_path`/`run_model`: --model of the run ("" / null with a program).
    LiveClearance(const FollowOptions &o, const WellOptions &well, const Survey &ref,
                  const std::string &survey_path, const std::string &run_model_path,
                  const ToolModel *run_model, const Context &ctx);
    ~LiveClearance();
    bool active() const { return !offsets_.empty(); }
    std::vector<std::string> header_lines(const std::string &unit) const;
    std::vector<std::string> columns() const;

    struct Cells {
        std::vector<double> sf; // per offset
        std::size_t min_offset = 0;
        double offset_md = 0, distance = 0; // m, of the minimum
        std::string status;
    };
    struct Alert {
        std::string message;
        std::vector<std::string> environment; // EOU_ALERT_* of --alert-exec
    };
    // The cells of station `r` (true azimuth = r.azi + azimuth_offset); first crossings of the
    // policy's levels go to `alerts`.
    void evaluate(const StationRow &r, double azimuth_offset, const std::string &source,
                  Cells &cells, std::vector<Alert> &alerts);
    std::string offset_name(std::size_t i) const { return offsets_[i].name; }
    bool below_stop() const { return below_stop_; }

private:
    struct Offset {
        std::string path, name;
        LoadedWell loaded;
        std::unique_ptr<OffsetScan> scan;
        std::vector<char> alerted; // per policy level
    };
    std::vector<Offset> offsets_;
    std::unique_ptr<ToolModel> own_model_;
    const ToolModel *model_ = nullptr;
    std::string model_path_;
    std::vector<ClearanceThreshold> policy_;
    ClearanceRuleOptions rule_;
    ClearanceOptions co_;
    Vec3 slot_{};
    double ref_radius_ = 0;
    std::string ref_source_, ref_diameter_source_;
    bool below_stop_ = false;
    ClearanceRow row_;
};

} // namespace eou::cli
