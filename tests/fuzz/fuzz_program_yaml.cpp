// libFuzzer target: survey program files (docs/survey-program.md §3). An accepted program has
// at least one leg, every leg a model path, and to_md strictly increasing with `end` last among
// the legs that give one.
#include "fuzz_common.hpp"

#include "eou/io/program_yaml.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    eou::fuzz::expect_clean([&] {
        const eou::io::ProgramFile p =
            eou::io::read_program_string(eou::fuzz::as_text(data, size), "fuzz.yaml", "dir");
        if (p.legs.empty()) __builtin_trap();
        const eou::io::ProgramLegSpec *prev = nullptr;
        for (std::size_t i = 0; i < p.legs.size(); ++i) {
            const auto &l = p.legs[i];
            if (l.model.empty()) __builtin_trap();
            if (!l.to_md_given) continue;
            if (l.to_md && !(std::isfinite(*l.to_md) && *l.to_md > 0)) __builtin_trap();
            if (prev && !prev->to_md) __builtin_trap(); // `end` before another leg
            if (prev && l.to_md && !(*l.to_md > *prev->to_md)) __builtin_trap();
            prev = &l;
        }
        if (p.parent.empty() != !p.kop_md) __builtin_trap();
    });
    return 0;
}
