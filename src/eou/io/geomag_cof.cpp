#include "eou/io/geomag_cof.hpp"

#include "eou/error.hpp"
#include "eou/io/text.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace eou::io {

namespace {

struct Field {
    std::string_view text;
    int column = 0; // 1-based
};

std::vector<Field> split_ws(const std::string& line) {
    std::vector<Field> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        if (i >= line.size()) break;
        const std::size_t a = i;
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        out.push_back({std::string_view(line).substr(a, i - a), static_cast<int>(a) + 1});
    }
    return out;
}

} // namespace

GeomagModel read_geomag_cof(std::istream& in, const std::string& name) {
    GeomagModel model;
    model.source = name;
    std::string line;
    int lineno = 0;
    auto fail = [&](int col, const std::string& what) -> void {
        throw InputError({name, lineno, col, ""}, what);
    };
    bool header = false, ended = false;
    struct Row {
        int n, m;
        double g, h, gd, hd;
    };
    std::vector<Row> rows;
    int nmax = 0;
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto f = split_ws(line);
        if (f.empty()) continue;
        if (!header) {
            if (f.size() < 2) fail(1, "header: expected 'EPOCH MODEL-NAME [RELEASE-DATE]'");
            const auto epoch = parse_real(f[0].text);
            if (!epoch || !std::isfinite(*epoch) || *epoch < 1900 || *epoch > 2200)
                fail(f[0].column, "header: epoch \"" + std::string(f[0].text) +
                                      "\" is not a decimal year");
            model.epoch = *epoch;
            model.name = std::string(f[1].text);
            if (f.size() > 2) model.release_date = std::string(f[2].text);
            header = true;
            continue;
        }
        // The terminator is one long run of 9s (degree 9 rows start with a lone "9").
        if (f.size() == 1 && f[0].text.size() >= 6 &&
            f[0].text.find_first_not_of('9') == std::string_view::npos) {
            ended = true;
            break;
        }
        if (f.size() != 6)
            fail(f.size() > 6 ? f[6].column : static_cast<int>(line.size()) + 1,
                 "expected 6 fields 'n m g h gdot hdot', found " + std::to_string(f.size()));
        double v[6];
        for (int i = 0; i < 6; ++i) {
            const auto x = parse_real(f[i].text);
            if (!x || !std::isfinite(*x))
                fail(f[i].column, "cannot parse \"" + std::string(f[i].text) + "\" as a finite number");
            v[i] = *x;
        }
        // Range first, conversion second: casting 1e300 to int is undefined behaviour.
        if (!(v[0] >= 1 && v[0] <= 13 && v[0] == std::floor(v[0])))
            fail(f[0].column, "degree n must be an integer in [1, 13]");
        const int n = static_cast<int>(v[0]);
        if (!(v[1] >= 0 && v[1] <= n && v[1] == std::floor(v[1])))
            fail(f[1].column, "order m must be an integer in [0, n]");
        const int m = static_cast<int>(v[1]);
        if (m == 0 && (v[3] != 0 || v[5] != 0))
            fail(f[3].column, "h and hdot must be 0 for order m = 0");
        rows.push_back({n, m, v[2], v[3], v[4], v[5]});
        nmax = std::max(nmax, n);
    }
    if (!header) throw InputError({name, 0, 0, ""}, "empty coefficient file: no header line");
    if (rows.empty()) throw InputError({name, lineno, 0, ""}, "no coefficient lines");
    (void)ended; // the 9999 terminator is optional
    model.degree = nmax;
    const std::size_t size = GeomagModel::index(nmax, nmax) + 1;
    model.g.assign(size, 0.0);
    model.h.assign(size, 0.0);
    model.gdot.assign(size, 0.0);
    model.hdot.assign(size, 0.0);
    std::vector<char> seen(size, 0);
    for (const Row& r : rows) {
        const std::size_t k = GeomagModel::index(r.n, r.m);
        if (seen[k])
            throw InputError({name, 0, 0, ""}, "coefficient n = " + std::to_string(r.n) + ", m = " +
                                                   std::to_string(r.m) + " is listed twice");
        seen[k] = 1;
        model.g[k] = r.g;
        model.h[k] = r.h;
        model.gdot[k] = r.gd;
        model.hdot[k] = r.hd;
    }
    for (int n = 1; n <= nmax; ++n)
        for (int m = 0; m <= n; ++m)
            if (!seen[GeomagModel::index(n, m)])
                throw InputError({name, 0, 0, ""}, "coefficient n = " + std::to_string(n) +
                                                       ", m = " + std::to_string(m) + " is missing");
    // WMM models are valid for five years from their epoch (WMM2025 technical report §1).
    model.valid_from = model.epoch;
    model.valid_to = model.epoch + 5.0;
    return model;
}

GeomagModel read_geomag_cof_file(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError({path, 0, 0, ""}, "cannot open the geomagnetic coefficient file");
    return read_geomag_cof(f, path);
}

const GeomagModel& builtin_wmm2025() {
    static const GeomagModel model = [] {
        std::istringstream in(builtin_wmm2025_text());
        GeomagModel m = read_geomag_cof(in, "built-in WMM2025.COF");
        m.source = "built in (copy of models/magnetic/WMM2025.COF)";
        return m;
    }();
    return model;
}

GeomagModel load_geomag_model(const std::string& name_or_path) {
    if (lower(name_or_path) == "wmm2025" || lower(name_or_path) == "wmm-2025") return builtin_wmm2025();
    if (ends_with(lower(name_or_path), ".cof")) return read_geomag_cof_file(name_or_path);
    throw Error("unknown magnetic model '" + name_or_path +
                "'; expected wmm2025 (built in) or the path of a .COF coefficient file");
}

} // namespace eou::io
