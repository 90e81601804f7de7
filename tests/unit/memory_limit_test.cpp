// input larger than memory fails cleanly (exit 2, a message, no partial output), never
// by the kernel's OOM killer. The CLI tests give the child a small EOU_MEMORY_LIMIT and an input
// that needs more; the limits sit well above what the binary needs to start and load a model
// (measured: VmPeak 10 MB for `eou run` on ISCWSA well #1) and well below what the input needs.
#include "cli/memory_limit.hpp"
#include "eou/error.hpp"
#include "cli/parallel.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <optional>
#include <stdexcept>

namespace {

using eou::cli::kMiB;
using eou::cli::MemoryLimitRequest;
using eou::test::run_cli;
using eou::test::source_path;
using eou::test::temp_dir;
using eou::test::write_file;
namespace fs = std::filesystem;

// ---- the EOU_MEMORY_LIMIT parser ----

TEST(MemoryLimit, ParsesSizes) {
    struct Case {
        const char *text;
        std::uint64_t bytes;
    };
    const Case cases[] = {
        {"500M", 500 * kMiB},       {"2G", 2048 * kMiB},     {"2g", 2048 * kMiB},
        {" 1.5GiB ", 1536 * kMiB},  {"64MB", 64 * kMiB},     {"65536K", 64 * kMiB},
        {"1T", 1024 * 1024 * kMiB}, {"33554432", 32 * kMiB}, {"100 M", 100 * kMiB},
    };
    for (const auto &c : cases) {
        const MemoryLimitRequest r = eou::cli::parse_memory_limit(c.text);
        EXPECT_EQ(r.mode, MemoryLimitRequest::Mode::Explicit) << c.text;
        EXPECT_EQ(r.bytes, c.bytes) << c.text;
    }
}

TEST(MemoryLimit, ParsesOffAndAuto) {
    EXPECT_EQ(eou::cli::parse_memory_limit("off").mode, MemoryLimitRequest::Mode::Off);
    EXPECT_EQ(eou::cli::parse_memory_limit("OFF").mode, MemoryLimitRequest::Mode::Off);
    EXPECT_EQ(eou::cli::parse_memory_limit("").mode, MemoryLimitRequest::Mode::Auto);
    EXPECT_EQ(eou::cli::parse_memory_limit("auto").mode, MemoryLimitRequest::Mode::Auto);
}

TEST(MemoryLimit, RejectsGarbageWithAClearMessage) {
    struct Case {
        const char *text;
        const char *reason;
    };
    const Case cases[] = {
        {"lots", "not a size"},
        {"12X", "unknown unit 'x'"},
        {"-5M", "not a size"},
        {"1.5.5G", "unknown unit"},
        {"M", "not a size"},
        {"2GG", "unknown unit 'gg'"},
        {"1M", "below the 32 MB"},
        {"9999999999T", "too large"},
        {"99999999999999999999999", "too large"},
    };
    for (const auto &c : cases) {
        try {
            eou::cli::parse_memory_limit(c.text);
            ADD_FAILURE() << c.text << " was accepted";
        } catch (const eou::Error &e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(std::string("EOU_MEMORY_LIMIT=\"") + c.text + "\""), std::string::npos)
                << m;
            EXPECT_NE(m.find(c.reason), std::string::npos) << c.text << ": " << m;
            EXPECT_NE(m.find("such as 500M or 2G"), std::string::npos) << m;
        }
    }
}

// ---- available memory from /proc and cgroup files (a fake root) ----

void put(const std::string &root, const std::string &rel, const std::string &text) {
    fs::create_directories(fs::path(root + rel).parent_path());
    write_file(root + rel, text);
}

const char *kMeminfo = "MemTotal:        8000000 kB\nMemFree:          100000 kB\n"
                       "MemAvailable:    4000000 kB\nSwapTotal:       1000000 kB\n"
                       "SwapFree:         500000 kB\n";

TEST(MemoryLimit, AvailableFromMeminfoWithoutCgroupLimit) {
    const std::string root = temp_dir();
    put(root, "/proc/meminfo", kMeminfo);
    put(root, "/proc/self/cgroup", "0::/user.slice/session-1.scope\n");
    put(root, "/sys/fs/cgroup/user.slice/session-1.scope/memory.max", "max\n");
    put(root, "/sys/fs/cgroup/user.slice/memory.max", "max\n");
    EXPECT_EQ(eou::cli::available_memory(root),
              std::optional<std::uint64_t>((4000000ull + 500000ull) * 1024));
    // Old kernels without MemAvailable: free + buffers + page cache.
    const std::string old = temp_dir();
    put(old, "/proc/meminfo", "MemFree: 100 kB\nBuffers: 20 kB\nCached: 3 kB\n");
    EXPECT_EQ(eou::cli::available_memory(old), std::optional<std::uint64_t>(123 * 1024));
    EXPECT_EQ(eou::cli::available_memory(temp_dir()), std::nullopt);
}

TEST(MemoryLimit, CgroupV2LimitOfAnAncestorCounts) {
    const std::string root = temp_dir();
    put(root, "/proc/meminfo", kMeminfo);
    put(root, "/proc/self/cgroup", "0::/a/b\n");
    put(root, "/sys/fs/cgroup/a/b/memory.max", "max\n");
    put(root, "/sys/fs/cgroup/a/memory.max", std::to_string(1024 * kMiB) + "\n");
    put(root, "/sys/fs/cgroup/a/memory.current", std::to_string(300 * kMiB) + "\n");
    put(root, "/sys/fs/cgroup/a/memory.stat",
        "anon 1\nfile 2\nactive_file 5\ninactive_file " + std::to_string(100 * kMiB) + "\n");
    // 1024 MB - (300 MB used - 100 MB reclaimable cache).
    EXPECT_EQ(eou::cli::available_memory(root), std::optional<std::uint64_t>(824 * kMiB));
    // The leaf's own, tighter limit wins.
    put(root, "/sys/fs/cgroup/a/b/memory.max", std::to_string(64 * kMiB) + "\n");
    put(root, "/sys/fs/cgroup/a/b/memory.current", std::to_string(16 * kMiB) + "\n");
    EXPECT_EQ(eou::cli::available_memory(root), std::optional<std::uint64_t>(48 * kMiB));
}

TEST(MemoryLimit, CgroupV1MemoryController) {
    const std::string root = temp_dir();
    put(root, "/proc/meminfo", kMeminfo);
    put(root, "/proc/self/cgroup", "5:cpu,cpuacct:/x\n4:memory:/docker/abc\n0::/\n");
    put(root, "/sys/fs/cgroup/memory/docker/abc/memory.limit_in_bytes", "9223372036854771712\n");
    put(root, "/sys/fs/cgroup/memory/docker/abc/memory.usage_in_bytes", "1000\n");
    EXPECT_EQ(eou::cli::available_memory(root),
              std::optional<std::uint64_t>((4000000ull + 500000ull) * 1024));
    put(root, "/sys/fs/cgroup/memory/docker/abc/memory.limit_in_bytes", std::to_string(512 * kMiB));
    put(root, "/sys/fs/cgroup/memory/docker/abc/memory.usage_in_bytes", std::to_string(200 * kMiB));
    put(root, "/sys/fs/cgroup/memory/docker/abc/memory.stat",
        "inactive_file 7\ntotal_inactive_file " + std::to_string(50 * kMiB) + "\n");
    EXPECT_EQ(eou::cli::available_memory(root), std::optional<std::uint64_t>(362 * kMiB));
}

TEST(MemoryLimit, CgroupPathNotVisibleUsesTheMountRoot) {
    // A container without a cgroup namespace: /proc/self/cgroup names a host path.
    const std::string root = temp_dir();
    put(root, "/proc/meminfo", kMeminfo);
    put(root, "/proc/self/cgroup", "0::/system.slice/docker-123.scope\n");
    put(root, "/sys/fs/cgroup/memory.max", std::to_string(256 * kMiB));
    put(root, "/sys/fs/cgroup/memory.current", std::to_string(56 * kMiB));
    EXPECT_EQ(eou::cli::available_memory(root), std::optional<std::uint64_t>(200 * kMiB));
}

// ---- worker threads hand their exceptions to the caller ----

TEST(MemoryLimit, ParallelForRethrowsBadAllocOfAWorkerOnTheCaller) {
    for (unsigned threads : {1u, 2u, 4u}) {
        std::vector<int> done(100, 0);
        try {
            eou::parallel_for(done.size(), threads, [&](std::size_t i) {
                // With several threads these throw on workers too; nothing may escape a
                // std::thread.
                if (i == 37)
                    throw std::bad_alloc();
                if (i == 80)
                    throw std::runtime_error("later index");
                done[i] = 1;
            });
            ADD_FAILURE() << "no exception with " << threads << " threads";
        } catch (const std::bad_alloc &) {
            // The lowest failing index, whatever the thread count.
        }
        for (std::size_t i = 0; i < 37; ++i)
            EXPECT_EQ(done[i], 1) << i << " with " << threads << " threads";
    }
}

// ---- the CLI under a small limit ----

class EnvVar {
public:
    EnvVar(const char *name, const std::string &value) : name_(name) {
        ::setenv(name, value.c_str(), 1);
    }
    ~EnvVar() { ::unsetenv(name_); }
    EnvVar(const EnvVar &) = delete;
    EnvVar &operator=(const EnvVar &) = delete;

private:
    const char *name_;
};

// A straight survey of `n` stations, 1 m apart (about 15 bytes a row).
std::string big_survey(const std::string &dir, std::size_t n) {
    return eou::test::write_straight_survey(dir + "/big.csv", n, 1, "12.5,45");
}

std::vector<std::string> files_in(const std::string &dir) {
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

constexpr std::size_t kBigStations =
    1'000'000; // 14 MB of CSV; compare runs it chunk by chunk but holds the survey (~49 MB resident)
// Larger than a 64 MB limit even for the survey alone (md, inc, azi, line: 28 B a station).
constexpr std::size_t kHugeStations = 3'000'000;
constexpr const char *kSmallLimit = "64M";

TEST(MemoryLimit, CompareOnASurveyLargerThanTheLimitExits2WithoutOutput) {
    if (eou::cli::kAddressSanitizer)
        GTEST_SKIP() << "no memory limit under AddressSanitizer";
    const std::string dir = temp_dir();
    const std::string survey = big_survey(dir, kHugeStations);
    const std::string out = dir + "/compare.csv";
    EnvVar env("EOU_MEMORY_LIMIT", kSmallLimit);
    const auto r =
        run_cli({"compare", "--model", source_path("models/stim300.yaml"), "--survey", survey,
                 "--tolerance", "h=1:75", "--time-per-station", "1", "--output", out});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(
        r.err.find("eou: error: out of memory while running 'compare' (limit 64 MB): the input is "
                   "too large to hold in memory; split the survey"),
        std::string::npos)
        << r.err;
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"big.csv"}) << "partial output left behind";
}

TEST(MemoryLimit, OffDisablesTheLimit) {
    if (eou::cli::kAddressSanitizer)
        GTEST_SKIP() << "no memory limit under AddressSanitizer";
    // The same run that fails under 64M succeeds without a limit (the machine has the memory).
    const std::string dir = temp_dir();
    const std::string survey = big_survey(dir, kBigStations);
    const std::string out = dir + "/compare.csv";
    EnvVar env("EOU_MEMORY_LIMIT", "off");
    const auto r =
        run_cli({"compare", "--model", source_path("models/stim300.yaml"), "--survey", survey,
                 "--tolerance", "h=1:75", "--time-per-station", "1", "--output", out});
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << ": " << r.err;
    EXPECT_TRUE(fs::exists(out));
}

TEST(MemoryLimit, SmallInputsRunUnderTheSmallLimit) {
    if (eou::cli::kAddressSanitizer)
        GTEST_SKIP() << "no memory limit under AddressSanitizer";
    // The limit is not so small that everything fails: the bundled example runs under it.
    EnvVar env("EOU_MEMORY_LIMIT", kSmallLimit);
    const auto r = run_cli({"compare", "--model", source_path("models/stim300.yaml"), "--survey",
                            source_path("surveys/thesis-wellbore-1.csv"), "--tolerance", "h=5cm",
                            "--policy", "capability"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(MemoryLimit, AllanOnASensorLogLargerThanTheLimitExits2WithoutOutput) {
    if (eou::cli::kAddressSanitizer)
        GTEST_SKIP() << "no memory limit under AddressSanitizer";
    // 4 M samples: 32 MB of doubles, 64 MB while the vector grows, beyond 64M with the binary.
    const std::string dir = temp_dir();
    std::string text = "gz_dps\n";
    text.reserve(4'000'000 * 4 + 8);
    for (int i = 0; i < 4'000'000; ++i)
        text += (i % 7 == 0) ? "-1\n" : (i % 3 == 0 ? "2\n" : "0\n");
    write_file(dir + "/log.csv", text);
    EnvVar env("EOU_MEMORY_LIMIT", kSmallLimit);
    const auto r = run_cli({"allan", "--input", dir + "/log.csv", "--rate", "100", "--output",
                            dir + "/adev.csv", "--plot", dir + "/adev.svg", "--emit-datasheet",
                            dir + "/sensor.yaml"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(
                  "eou: error: out of memory while running 'allan' (limit 64 MB): the input is too "
                  "large to hold in memory; split the sensor log"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"log.csv"}) << "partial output left behind";
}

TEST(MemoryLimit, GarbageInTheEnvironmentIsAUsageError) {
    EnvVar env("EOU_MEMORY_LIMIT", "lots");
    const auto r = run_cli({"--version"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("eou: error: EOU_MEMORY_LIMIT=\"lots\": not a size"), std::string::npos)
        << r.err;
}

} // namespace
