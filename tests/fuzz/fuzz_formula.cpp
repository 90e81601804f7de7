// libFuzzer target: formula terms (docs/ipm-yaml.md §7). Any text is parsed as a formula; an
// accepted one is evaluated at a few stations. Formulas are expressions only: an evaluation that
// changes a variable (an assignment that slipped through) is a finding.
#include "fuzz_common.hpp"

#include "eou/formula.hpp"

#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    eou::fuzz::expect_clean([&] {
        eou::FormulaVariables v;
        const eou::Formula f(eou::fuzz::as_text(data, size), &v, {"fuzz.yaml", 1, 1, "formula"});
        const double mds[3] = {0.0, 30.0, 1000.0}, incs[3] = {0.0, 0.5, 1.5};
        for (int k = 0; k < 3; ++k) {
            v.md = mds[k];
            v.md_prev = mds[k] - 30.0;
            v.dmd = 30.0;
            v.inc = incs[k];
            v.inc_prev = incs[k] * 0.9;
            v.azt = v.az = 0.7;
            v.dip = 1.2;
            v.bfield = 50000;
            v.gfield = 9.80665;
            v.lat = 1.0;
            const eou::FormulaVariables before = v;
            (void)f.eval(); // NaN/Inf are the engine's to handle (replaced by 0 with a warning)
            if (std::memcmp(&before, &v, sizeof v) != 0) __builtin_trap();
        }
    });
    return 0;
}
