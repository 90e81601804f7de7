// libFuzzer target: raw tool log reader (docs/raw-survey.md §1) and the station attitude of every
// reading it accepts. A reading the reader accepts must give a finite attitude (inclination,
// azimuth, toolfaces, QC quantities): a non-finite one would reach eou survey's table.
#include "fuzz_common.hpp"

#include "eou/io/raw_survey_csv.hpp"
#include "eou/raw_survey.hpp"

#include <cmath>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    eou::fuzz::expect_clean([&] {
        std::istringstream in(eou::fuzz::as_text(data, size));
        const eou::io::RawSurveyLog log = eou::io::read_raw_survey_csv(in, "fuzz.csv");
        for (const auto &r : log.readings) {
            const eou::Vec3 b = log.has_b ? r.b : eou::Vec3{1, 0, 0};
            const eou::StationAttitude a = eou::magnetic_attitude(r.g, b, 0.05 * 3.14159265 / 180);
            for (double v :
                 {a.inc, a.azi, a.gravity_toolface, a.magnetic_toolface, a.gtotal, a.btotal, a.dip})
                if (!std::isfinite(v))
                    __builtin_trap();
        }
    });
    return 0;
}
