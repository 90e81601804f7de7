// libFuzzer target: .COF geomagnetic coefficient reader (docs/magnetic-reference.md §3) and one
// evaluation of every model it accepts, at a site and date inside the model's validity: the
// field must be finite (eou magref and the survey metadata fill take it as is).
#include "fuzz_common.hpp"

#include "eou/geomag.hpp"
#include "eou/io/geomag_cof.hpp"

#include <cmath>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    eou::fuzz::expect_clean([&] {
        std::istringstream in(eou::fuzz::as_text(data, size));
        const eou::GeomagModel m = eou::io::read_geomag_cof(in, "fuzz.COF");
        eou::GeomagPoint p;
        p.latitude = 0.9;
        p.longitude = 0.3;
        p.height = 100;
        p.year = m.valid_from;
        const eou::GeomagField f = eou::evaluate_geomag(m, p);
        for (double v : {f.x, f.y, f.z, f.h, f.f, f.x_dot, f.f_dot})
            if (!std::isfinite(v))
                __builtin_trap();
    });
    return 0;
}
