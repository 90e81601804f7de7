// Following a survey: see follow.hpp and docs/cli.md "Following a survey".
#include "cli/follow.hpp"

#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/table.hpp"
#include "eou/validity.hpp"
#include "eou/model_hash.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <istream>
#include <limits>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace eou::cli {

void FollowOptions::add(CLI::App &cmd) {
    CLI::Option *f = cmd.add_flag(
        "--follow", follow,
        "Read the survey as it arrives and write each station's row as soon as its line "
        "is complete (a pipe or terminal until it closes; a file like tail -f)");
    cmd.add_option("--idle-timeout", idle_timeout,
                   "With --follow: end the run when no input has arrived for SECONDS (0: never)")
        ->capture_default_str()
        ->needs(f);
    cmd.add_option("--on-error", on_error,
                   "Bad survey rows: stop (exit 2 at the first; rows already written stay) or "
                   "skip (warn and go on). Default: stop with --follow, else all errors at once")
        ->check(CLI::IsMember({"stop", "skip"}));
    CLI::Option *t = cmd.add_option(
        "--tolerance,-t", tolerances,
        "AXIS=LIMIT (h=5cm, h=1:75, n=2cm, tvd=10cm; repeatable): adds a status column "
        "and an alert on stderr at the first station exceeding each limit");
    cmd.add_option("--tolerance-policy", tolerance_policy,
                   "as-built (|offset from vertical| + K sigma) or capability (K sigma only)")
        ->check(CLI::IsMember({"as-built", "capability"}))
        ->capture_default_str()
        ->needs(t);
    cmd.add_option("--metric", metric,
                   "How h is judged: axis (N and E separately) or semi-major (horizontal ellipse)")
        ->check(CLI::IsMember({"axis", "semi-major"}))
        ->capture_default_str()
        ->needs(t);
    cmd.add_option("--alert-exec", alert_exec,
                   "Shell command started (not waited for) at each tolerance or clearance alert; "
                   "the alert is in EOU_ALERT_MESSAGE, EOU_ALERT_MD_M, EOU_ALERT_LINE and "
                   "EOU_ALERT_TOLERANCE or EOU_ALERT_OFFSET, EOU_ALERT_LEVEL, EOU_ALERT_SF");
    CLI::Option *off = cmd.add_option(
        "--offset", offsets,
        "Offset survey CSV, folder of CSVs or glob (repeatable; slot metadata as for eou "
        "clearance): adds sf_<offset>, min_sf, ... columns and an alert at the first station "
        "below each clearance policy level");
    cmd.add_option("--offset-model", offset_model,
                   "Error model of the offsets (default: --model)")
        ->needs(off);
    clearance.add_diameters(cmd);
    clearance.add_rule(cmd);
    cmd.add_option("--clearance-policy", clearance_policy,
                   "SF thresholds file, lines 'name: SF' as eou clearance --policy (default: "
                   "stop 1.0, caution 1.5)")
        ->needs(off);
}

// ---- FollowInput ---------------------------------------------------------------------------

FollowInput::FollowInput(const std::string &path, std::istream &stdin_stream, double idle_timeout_s)
    : name_(path == "-" ? "<stdin>" : path), idle_s_(idle_timeout_s),
      last_data_(std::chrono::steady_clock::now()) {
    if (!(idle_timeout_s >= 0) || !std::isfinite(idle_timeout_s))
        throw Error("--idle-timeout must be a number of seconds >= 0");
    if (path == "-") {
        if (&stdin_stream == &std::cin)
            fd_ = 0;
        else
            stream_ = &stdin_stream;
        return;
    }
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0)
        throw InputError({path, 0, 0, ""}, "cannot open survey file");
    own_fd_ = true;
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode)) {
        tail_ = true;
        inotify_ = ::inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
        if (inotify_ >= 0 && ::inotify_add_watch(inotify_, path.c_str(), IN_MODIFY) < 0) {
            ::close(inotify_);
            inotify_ = -1; // the 100 ms re-check alone
        }
    }
}

FollowInput::~FollowInput() {
    if (own_fd_)
        ::close(fd_);
    if (inotify_ >= 0)
        ::close(inotify_);
}

int FollowInput::remaining_ms() const {
    if (idle_s_ <= 0)
        return -1;
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_data_).count();
    const double left = idle_s_ - spent;
    return left <= 0 ? 0 : static_cast<int>(std::ceil(left * 1000.0));
}

bool FollowInput::wait_readable(int ms) {
    pollfd p{fd_, POLLIN, 0};
    for (;;) {
        const int r = ::poll(&p, 1, ms);
        if (r > 0)
            return true;
        if (r == 0)
            return false;
        if (errno != EINTR)
            return true; // let read() report the problem
    }
}

bool FollowInput::input_ready() const {
    if (stream_) return true; // in memory: never waits
    if (timed_out_) return false;
    if (tail_) {
        struct stat st {};
        const off_t at = ::lseek(fd_, 0, SEEK_CUR);
        return ::fstat(fd_, &st) == 0 && at >= 0 && st.st_size > at;
    }
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
}

std::size_t FollowInput::read_some(char *dst, std::size_t n) {
    if (stream_) { // an in-memory stream (tests): whatever it holds, then the end
        if (!stream_->good() || !stream_->rdbuf())
            return 0;
        const std::streamsize got = stream_->rdbuf()->sgetn(dst, static_cast<std::streamsize>(n));
        if (got <= 0)
            stream_->setstate(std::ios::eofbit);
        return got > 0 ? static_cast<std::size_t>(got) : 0;
    }
    if (timed_out_)
        return 0;
    bool announced = false;
    auto about_to_wait = [&] {
        if (!announced && before_wait)
            before_wait();
        announced = true;
    };
    for (;;) {
        if (!tail_) {
            // A pipe or terminal: flush the rows, then block until bytes, the end or the timeout.
            if (!wait_readable(0)) {
                about_to_wait();
                if (!wait_readable(remaining_ms())) {
                    timed_out_ = true;
                    return 0;
                }
            }
        }
        const ssize_t got = ::read(fd_, dst, n);
        if (got > 0) {
            last_data_ = std::chrono::steady_clock::now();
            return static_cast<std::size_t>(got);
        }
        if (got < 0) {
            if (errno == EINTR || errno == EAGAIN)
                continue;
            throw InputError({name_, 0, 0, ""},
                             std::string("cannot read the survey: ") + std::strerror(errno));
        }
        if (!tail_)
            return 0; // closed: the end
        // The end of the file for now: wait for appended bytes.
        about_to_wait();
        const int left = remaining_ms();
        if (left == 0) {
            timed_out_ = true;
            return 0;
        }
        const int slice = left < 0 ? 100 : std::min(left, 100);
        if (inotify_ >= 0) {
            pollfd p{inotify_, POLLIN, 0};
            if (::poll(&p, 1, slice) > 0) {
                char events[4096];
                while (::read(inotify_, events, sizeof events) > 0) {
                }
            }
        } else {
            ::usleep(static_cast<useconds_t>(slice) * 1000u);
        }
    }
}

// ---- TableOutput ---------------------------------------------------------------------------

TableOutput::TableOutput(const std::string &path, std::ostream &stdout_stream, bool follow)
    : path_(path) {
    if (follow && path != "-") {
        struct stat st {};
        const bool regular = ::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode);
        if (regular) {
            const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
            if (fd < 0)
                throw OutputError(path +
                                  ": cannot create the output file: " + std::strerror(errno));
            direct_buf_ = std::make_unique<io::FdStreamBuf>(fd, true);
            direct_ = std::make_unique<std::ostream>(direct_buf_.get());
            out_ = direct_.get();
            return;
        }
    }
    atomic_ = std::make_unique<io::AtomicFile>(path, stdout_stream); // devices: in place
    out_ = &atomic_->stream();
}

TableOutput::~TableOutput() = default;

void TableOutput::commit() {
    if (atomic_)
        return atomic_->commit();
    direct_->flush();
    if (const int e = direct_buf_->close())
        throw OutputError(path_ + ": cannot write the output file: " + std::strerror(e));
}

void TableOutput::keep_written() noexcept {
    try {
        out_->flush();
        if (direct_buf_)
            direct_buf_->close();
    } catch (...) {
    }
}

// ---- AlertExec -----------------------------------------------------------------------------

AlertExec::~AlertExec() {
    reap();
}

void AlertExec::reap() {
    running_.erase(std::remove_if(running_.begin(), running_.end(),
                                  [](pid_t pid) {
                                      int status = 0;
                                      return ::waitpid(pid, &status, WNOHANG) != 0;
                                  }),
                   running_.end());
}

void AlertExec::run(const std::vector<std::string> &environment) {
    if (command_.empty())
        return;
    reap();
    std::vector<std::string> env_text;
    for (char **e = environ; e && *e; ++e)
        if (std::strncmp(*e, "EOU_ALERT_", 10) != 0)
            env_text.emplace_back(*e);
    for (const auto &e : environment)
        env_text.push_back(e);
    std::vector<char *> envp;
    for (auto &e : env_text)
        envp.push_back(e.data());
    envp.push_back(nullptr);
    std::string sh = "sh", dash_c = "-c", cmd = command_;
    char *argv[] = {sh.data(), dash_c.data(), cmd.data(), nullptr};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, 2, 1);
    pid_t pid = 0;
    const int rc = ::posix_spawn(&pid, "/bin/sh", &fa, nullptr, argv, envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        ctx_.warn("cannot start the --alert-exec command '" + command_ + "': " + std::strerror(rc));
        return;
    }
    running_.push_back(pid);
}

// ---- LiveTolerance -------------------------------------------------------------------------

LiveTolerance::LiveTolerance(const FollowOptions &o) {
    for (const auto &t : o.tolerances)
        tolerances_.push_back(parse_tolerance(t));
    rule_.policy =
        o.tolerance_policy == "capability" ? TolerancePolicy::Capability : TolerancePolicy::AsBuilt;
    rule_.metric = o.metric == "axis" ? HorizontalMetric::Axis : HorizontalMetric::SemiMajor;
    alerted_.assign(tolerances_.size(), 0);
}

std::vector<std::string> LiveTolerance::header_lines(const std::string &k_text) const {
    if (!active())
        return {};
    std::string ts = "tolerances:";
    for (const auto &t : tolerances_)
        ts += " " + t.text;
    return {ts + " (judged at K = " + k_text + " sigma)",
            "tolerance policy: " + policy_description(rule_),
            "status: the tolerances exceeded at the station ('exceeded AXIS=LIMIT ...'), empty "
            "when every one is met"};
}

std::string LiveTolerance::status(const StationRow &r, const std::string &source,
                                  std::vector<Alert> &alerts) {
    std::string cell;
    for (std::size_t i = 0; i < tolerances_.size(); ++i) {
        const Tolerance &t = tolerances_[i];
        const double value = tolerance_value(t, rule_, r);
        if (!(utilisation(t, r.md, value) > 1))
            continue;
        cell += (cell.empty() ? "exceeded " : " ") + t.text;
        if (alerted_[i])
            continue;
        alerted_[i] = 1;
        alerts.push_back({source + ":" + std::to_string(r.line) + ": MD " +
                              io::number_text(r.md, 10) + " m: tolerance " + t.text +
                              " exceeded (" + std::string(policy_name(rule_.policy)) + " value " +
                              io::number_text(value, 6) + " m > limit " +
                              io::number_text(limit_at(t, r.md), 6) + " m)",
                          t.text});
    }
    // Outside the model's validity no tolerance is shown to hold (docs/gyro-model.md §6): the
    // station fails as compare, report and batch judge it, with one alert at the first.
    if (r.validity) {
        cell += (cell.empty() ? "" : "; ") + std::string("outside validity");
        if (!alerted_validity_) {
            alerted_validity_ = true;
            alerts.push_back({source + ":" + std::to_string(r.line) + ": MD " +
                                  io::number_text(r.md, 10) + " m: outside the model's validity (" +
                                  ValidityCheck::names(r.validity) +
                                  "): the tolerances are not shown to hold there",
                              "validity"});
        }
    }
    return cell;
}

// ---- LiveClearance -------------------------------------------------------------------------

LiveClearance::LiveClearance(const FollowOptions &o, const WellOptions &well, const Survey &ref,
                             const std::string &survey_path, const std::string &run_model_path,
                             const ToolModel *run_model, const Context &ctx)
    : rule_(o.clearance) {
    const bool rule_given = o.clearance.k != ClearanceRuleOptions{}.k ||
                            o.clearance.sigma_pa != ClearanceRuleOptions{}.sigma_pa ||
                            o.clearance.surface_margin != ClearanceRuleOptions{}.surface_margin ||
                            !o.clearance.reference_diameter.empty() ||
                            !o.clearance.offset_diameter.empty();
    if (o.offsets.empty()) {
        if (rule_given)
            throw InputError({"--offset", 0, 0, ""},
                             "--k, --sigma-pa, --surface-margin and the hole diameters apply to "
                             "the clearance against offsets; expected --offset OFFSET");
        return;
    }
    co_ = o.clearance.options(); // scan 3-D, stations only, independent wells
    policy_ = io::read_clearance_policy(o.clearance_policy);
    ref_source_ = ref.source;
    slot_ = io::survey_slot(ref);
    const io::HoleDiameter ref_d = io::hole_diameter(ref, ref.source, o.clearance.reference_diameter,
                                                     "--reference-diameter");
    ref_radius_ = 0.5 * ref_d.metres;
    ref_diameter_source_ = ref_d.source;
    model_path_ = o.offset_model.empty() ? run_model_path : o.offset_model;
    if (model_path_.empty())
        throw InputError({"--offset-model", 0, 0, ""},
                         "a survey program has no one model for the offsets; expected "
                         "--offset-model FILE with --offset");
    if (!o.offset_model.empty() || !run_model) {
        own_model_ = std::make_unique<ToolModel>(io::load_model_file(model_path_));
        for (const auto &w : own_model_->load_warnings)
            ctx.warn(w);
        model_ = own_model_.get();
    } else {
        model_ = run_model;
    }
    const std::vector<std::string> paths = expand_offsets(o.offsets);
    std::ifstream no_stdin;
    for (const auto &path : paths) {
        if (path == "-")
            throw InputError({"--offset", 0, 0, ""}, "offsets cannot come from stdin");
        std::error_code ec;
        if (survey_path != "-" && std::filesystem::equivalent(path, survey_path, ec))
            throw InputError({path, 0, 0, ""},
                             "offset is the survey of the run itself (the reference)");
        if (path.size() > 5 && (path.ends_with(".yaml") || path.ends_with(".yml")))
            throw InputError({path, 0, 0, ""},
                             "a survey program as a live offset is not supported (sidetracks are "
                             "evaluated by eou clearance); expected an offset survey CSV");
        Offset off;
        off.path = path;
        off.name = std::filesystem::path(path).stem().string();
        for (const auto &other : offsets_)
            if (other.name == off.name)
                throw InputError({path, 0, 0, ""},
                                 "two offsets named '" + off.name + "' (" + other.path + " and " +
                                     path + "); expected distinct file names (the columns are "
                                     "sf_<file name>)");
        off.loaded = load_clearance_well(path, *model_, well, o.clearance.offset_diameter,
                                         "--offset-diameter", no_stdin);
        for (const auto &w : off.loaded.warnings)
            ctx.warn(w);
        const ClearanceWell &cw = *off.loaded.well;
        // The per-term state of the offset now, so the first station does not wait for it.
        (void)cw.covariance(cw.point_at(cw.md(0)));
        off.scan = std::make_unique<OffsetScan>(cw, std::vector<std::string>{}, ref_radius_, co_);
        off.alerted.assign(policy_.size(), 0);
        offsets_.push_back(std::move(off));
    }
}

LiveClearance::~LiveClearance() = default;

std::vector<std::string> LiveClearance::header_lines(const std::string &unit) const {
    if (!active())
        return {};
    auto num = [](double v, int d = 10) { return io::number_text(v, d); };
    std::vector<std::string> h;
    h.push_back("clearance " + clearance_rule_line());
    h.push_back("clearance parameters: " + rule_.parameters_text() +
                ", scan 3d (closest point of each offset), at each station of the run as it "
                "arrives");
    h.push_back("clearance " + independent_sigma_line());
    h.push_back("clearance " + clearance_covariance_line() +
                "; reference covariance: the station's (1 sigma)");
    h.push_back("clearance reference: " + ref_source_ + ", slot N " + num(slot_[0]) + " m, E " +
                num(slot_[1]) + " m, TVD " + num(slot_[2]) + " m, hole radius " +
                num(ref_radius_, 6) + " m (" + ref_diameter_source_ + ")");
    for (const auto &off : offsets_) {
        const ClearanceWell &w = *off.loaded.well;
        h.push_back("offset " + off.name + ": " + off.path + ", model " +
                    model_->info.short_name + " (" + model_path_ + ", sha256 " +
                    model_hash(*model_) + "), " + std::to_string(w.size()) +
                    " stations, hole radius " + num(w.hole_radius(), 6) + " m (" +
                    off.loaded.diameter_source + "); column sf_" + off.name);
    }
    h.push_back("clearance " + clearance_policy_line(policy_));
    h.push_back("clearance columns: sf_<offset> the SF against each offset at its closest point; "
                "min_sf the least of them, min_sf_offset its offset, min_sf_offset_md (" + unit +
                ") the MD of its closest point, min_sf_distance (" + unit +
                ") the centre-to-centre distance; clearance_status the policy level of min_sf");
    return h;
}

std::vector<std::string> LiveClearance::columns() const {
    std::vector<std::string> c;
    if (!active())
        return c;
    for (const auto &off : offsets_)
        c.push_back("sf_" + off.name);
    for (const char *n :
         {"min_sf", "min_sf_offset", "min_sf_offset_md", "min_sf_distance", "clearance_status"})
        c.emplace_back(n);
    return c;
}

void LiveClearance::evaluate(const StationRow &r, double azimuth_offset, const std::string &source,
                             Cells &cells, std::vector<Alert> &alerts) {
    cells.sf.resize(offsets_.size());
    PathPoint p;
    p.md = r.md;
    p.inc = r.inc;
    p.azi = r.azi + azimuth_offset;
    p.r = {slot_[0] + r.north, slot_[1] + r.east, slot_[2] + r.tvd};
    p.at_station = true;
    double min_sf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < offsets_.size(); ++i) {
        Offset &off = offsets_[i];
        // The 3-D scan always finds a point (the path's closest, clamped to its ends).
        if (!off.scan->evaluate(p, r.cov, nullptr, row_))
            throw InternalError("clearance: no closest point on offset " + off.path);
        cells.sf[i] = row_.sf;
        if (row_.sf < min_sf) {
            min_sf = row_.sf;
            cells.min_offset = i;
            cells.offset_md = row_.offset_md;
            cells.distance = row_.distance;
        }
        // The levels from the highest threshold down, so caution comes before stop.
        for (std::size_t l = policy_.size(); l-- > 0;) {
            const ClearanceThreshold &t = policy_[l];
            if (!(row_.sf < t.below) || off.alerted[l])
                continue;
            off.alerted[l] = 1;
            const std::string md = io::number_text(r.md, 10);
            const std::string sf = io::number_text(row_.sf, 6);
            alerts.push_back(
                {source + ":" + std::to_string(r.line) + ": MD " + md + " m: SF " + sf +
                     " against offset " + off.name + " (" + off.path + ", closest at MD " +
                     io::number_text(row_.offset_md, 8) + " m, centre distance " +
                     io::number_text(row_.distance, 6) + " m) is below " + t.name + " (SF < " +
                     io::number_text(t.below, 10) + ")",
                 {"EOU_ALERT_MD_M=" + md, "EOU_ALERT_LINE=" + std::to_string(r.line),
                  "EOU_ALERT_OFFSET=" + off.path, "EOU_ALERT_LEVEL=" + t.name,
                  "EOU_ALERT_SF=" + sf}});
        }
    }
    cells.status = io::clearance_status(min_sf, policy_);
    if (min_sf < io::clearance_stop(policy_))
        below_stop_ = true;
}

} // namespace eou::cli
