// libFuzzer target: the output names of eou batch (src/cli/batch_driver.hpp). Lines of the input
// are hole IDs; their names must be distinct, non-empty, within kMaxHoleFileName bytes, safe as
// file names (no '/', NUL, "." or ".."), never "summary", and the same on a second call.
#include "fuzz_common.hpp"

#include "cli/batch_driver.hpp"

#include <algorithm>
#include <set>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    std::vector<std::string> holes;
    std::istringstream in(eou::fuzz::as_text(data, size));
    std::string line;
    while (std::getline(in, line) && holes.size() < 200) holes.push_back(line);
    std::sort(holes.begin(), holes.end());
    holes.erase(std::unique(holes.begin(), holes.end()), holes.end());
    eou::fuzz::expect_clean([&] {
        const auto names = eou::cli::hole_output_names(holes);
        if (names.size() != holes.size()) __builtin_trap();
        std::set<std::string> seen;
        for (const auto &n : names) {
            if (n.empty() || n.size() > eou::cli::kMaxHoleFileName || n == "." || n == ".." ||
                n == "summary" || n.find('/') != std::string::npos ||
                n.find('\0') != std::string::npos || !seen.insert(n).second)
                __builtin_trap();
        }
        if (eou::cli::hole_output_names(holes) != names) __builtin_trap();
    });
    return 0;
}
