// model_hash.hpp: canonical model text; SHA-256 (FIPS 180-4) by nettle.
#include "eou/model_hash.hpp"

#include <nettle/sha2.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <istream>
#include <map>
#include <vector>

namespace eou {

namespace {

std::string num(double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return buf;
}

std::string opt(const std::optional<double>& v) { return v ? num(*v) : std::string("none"); }

// Lower-case hex of the digest of `ctx`.
std::string digest_hex(sha256_ctx& ctx);

} // namespace

std::string sha256_hex(const std::string& data) {
    sha256_ctx ctx;
    sha256_init(&ctx);
    sha256_update(&ctx, data.size(), reinterpret_cast<const std::uint8_t*>(data.data()));
    return digest_hex(ctx);
}

std::string sha256_hex(std::istream& in) {
    sha256_ctx ctx;
    sha256_init(&ctx);
    std::vector<char> block(1 << 16);
    while (in) {
        in.read(block.data(), static_cast<std::streamsize>(block.size()));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (got > 0) sha256_update(&ctx, got, reinterpret_cast<const std::uint8_t*>(block.data()));
    }
    return digest_hex(ctx);
}

namespace {

std::string digest_hex(sha256_ctx& ctx) {
    std::uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx, sizeof digest, digest);
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(2 * sizeof digest);
    for (const std::uint8_t b : digest) {
        out += kHex[b >> 4];
        out += kHex[b & 0xf];
    }
    return out;
}

} // namespace

std::string canonical_formula(const std::string& text) {
    static const std::map<std::string, std::string> alias = {
        {"tmd", "md"}, {"btotal", "bfield"}, {"mtot", "bfield"}, {"g", "gfield"}, {"gtot", "gfield"},
        {"latitude", "lat"}, {"azprev", "aztprev"}, {"erot", "earthrate"}, {"azi", "az"}, {"sqr", "sqrt"}};
    std::string out, id;
    auto flush = [&] {
        if (id.empty()) return;
        auto it = alias.find(id);
        out += it == alias.end() ? id : it->second;
        id.clear();
    };
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
        if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' ||
            (!id.empty() && std::isdigit(static_cast<unsigned char>(c)))) {
            id += c;
            continue;
        }
        flush();
        if (!std::isspace(static_cast<unsigned char>(c))) out += c;
    }
    flush();
    return out.empty() ? "0" : out;
}

std::string canonical_term_text(const ErrorTerm& t) {
    std::string s = "term " + t.code + "\n";
    s += " weighting " + std::string(weighting_name(t.weighting)) + "\n";
    if (t.weighting == Weighting::Formula) {
        s += " depth " + canonical_formula(t.formula.depth) + "\n";
        s += " inclination " + canonical_formula(t.formula.inclination) + "\n";
        s += " azimuth " + canonical_formula(t.formula.azimuth) + "\n";
        if (t.formula.has_singular)
            s += " singular " + canonical_formula(t.formula.north) + " " + canonical_formula(t.formula.east) + " " +
                 canonical_formula(t.formula.vertical) + "\n";
    }
    s += " recurrence " + std::to_string(static_cast<int>(t.recurrence.type)) + " " + std::to_string(static_cast<int>(t.recurrence.factor)) + "\n";
    s += " magnitude " + num(t.magnitude) + "\n";
    s += std::string(" propagation ") + propagation_letter(t.propagation) + "\n";
    s += " active_inc " + opt(t.active_inc_min) + " " + opt(t.active_inc_max) + "\n";
    s += " carry " + std::to_string(static_cast<int>(t.carry)) + " enabled " + (t.enabled ? "1" : "0") +
         " replaced_by_filter " + (t.replaced_by_filter ? "1" : "0") + "\n";
    return s;
}

std::string canonical_model_text(const ToolModel& m) {
    const ModelParameters& p = m.parameters;
    std::string s = "eou-canonical-model 1\n";
    s += "inc_gate " + num(p.inc_min) + " " + num(p.inc_max) + "\n";
    s += "vertical_inc_limit " + num(p.vertical_inc_limit) + "\n";
    s += std::string("first_station_full_interval ") + (p.first_station_full_interval ? "1" : "0") + "\n";
    s += "xcl " + num(p.xcl_tortuosity) + " " + std::to_string(static_cast<int>(p.xcla_angle_form)) + " " + num(p.xcl_prev_vertical_limit) + "\n";
    s += "misalignment_min_course_length " + num(p.misalignment_min_course_length) + "\n";
    s += "noise_reduction_factor " + num(p.noise_reduction_factor) + "\n";
    s += "earth_rate " + num(p.earth_rate) + "\n";
    const WellParameters& w = p.well;
    s += "well " + opt(w.latitude) + " " + opt(w.gravity) + " " + opt(w.btotal) + " " + opt(w.dip) + " " +
         opt(w.declination) + " " + opt(w.convergence) + "\n";
    if (p.has_gyro) {
        const GyroParameters& g = p.gyro;
        s += "gyro " + std::to_string(static_cast<int>(g.configuration)) + " " + std::to_string(static_cast<int>(g.mode)) + " " +
             num(g.static_end_inc) + " " + num(g.init_inc) + " " + num(g.continuous_end_inc) + " " + opt(g.running_speed) + " " +
             num(g.stop_time) + " " + opt(g.station_time) + " " + opt(g.min_distance_between_inits) + " " +
             std::to_string(static_cast<int>(g.initialisation)) + " " + std::to_string(static_cast<int>(g.random_walk_propagation)) + "\n";
    }
    for (const ErrorTerm& t : m.terms) s += canonical_term_text(t);
    return s;
}

std::string model_hash(const ToolModel& m) { return sha256_hex(canonical_model_text(m)); }

} // namespace eou
