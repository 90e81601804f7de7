// Following a survey: see follow.hpp and docs/cli.md "Following a survey".
#include "cli/follow.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"
#include "eou/validity.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iostream>
#include <istream>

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
                   "Shell command started (not waited for) at each tolerance alert; the alert is "
                   "in EOU_ALERT_MESSAGE, EOU_ALERT_MD_M, EOU_ALERT_TOLERANCE, EOU_ALERT_LINE")
        ->needs(t);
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

} // namespace eou::cli
