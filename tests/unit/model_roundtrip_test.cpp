// Every model eou ships or tests with, written in each interchange format and read back, is
// the same model: the same hash and the same covariances on a 3-D well. A writer whose format
// cannot hold a field must refuse with a message naming it, never drop it (a COMPASS .IPM
// without `carry:` turned GYRO-NS-CT's cov_nn at TD from 35581 into 7864 m²).
#include "test_util.hpp"

#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/ipm_yaml_writer.hpp"
#include "eou/io/iscwsa_json.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/model_hash.hpp"
#include "eou/propagate.hpp"
#include "eou/well.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace eou;

namespace {

std::vector<std::string> model_files() {
    std::vector<std::string> out;
    auto add_dir = [&](const std::string& dir, const std::string& ext) {
        for (const auto& e : fs::directory_iterator(test::source_path(dir)))
            if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path().string());
    };
    add_dir("models", ".yaml");
    add_dir("tests/data/owsg", ".json");
    add_dir("tests/data/iscwsa", ".yaml");
    std::sort(out.begin(), out.end());
    return out;
}

struct Format {
    const char* name;
    std::function<std::string(const ToolModel&)> write;
    std::function<ToolModel(const std::string&)> read;
};

const Format kFormats[] = {
    {"yaml", [](const ToolModel& m) { return io::write_ipm_yaml(m); },
     [](const std::string& t) { return io::load_ipm_yaml_string(t, "roundtrip.yaml"); }},
    {"json", [](const ToolModel& m) { return io::write_iscwsa_json(m); },
     [](const std::string& t) { return io::load_iscwsa_json_string(t, "roundtrip.json"); }},
    {"ipm", [](const ToolModel& m) { return io::write_compass_ipm(m); },
     [](const std::string& t) { return io::load_compass_ipm_string(t, "roundtrip.ipm"); }},
};

PropagationResult run_on_well(const ToolModel& m, const Survey& s) {
    WellParameters cli; // ISCWSA test well #1 values
    cli.latitude = 60 * units::kDeg;
    cli.gravity = 9.80665;
    cli.btotal = 50000;
    cli.dip = 72 * units::kDeg;
    cli.declination = -4 * units::kDeg;
    cli.convergence = 0;
    const PreparedWell w = prepare_well(m, s, cli, PositionMethod::MinimumCurvature);
    PropagationOptions o;
    o.time.running_speed = 500.0; // m/h, for continuous gyro terms
    return propagate(m, w.geometry, w.params, o);
}

} // namespace

TEST(ModelRoundTrip, EveryFormatKeepsHashAndCovarianceOrRefusesNamingTheField) {
    // A 3-D well inside every model's validity: vertical to 300 m, build to 50 deg while
    // turning from 20 to 80 deg azimuth, 30 m stations to 2400 m.
    Survey s;
    s.source = "roundtrip-well";
    for (int k = 0; k <= 80; ++k) {
        const double md = 30.0 * k;
        const double f = std::clamp((md - 300.0) / 1500.0, 0.0, 1.0);
        s.md.push_back(md);
        s.inc.push_back(50.0 * f * units::kDeg);
        s.azi.push_back((20.0 + 60.0 * f) * units::kDeg);
        s.line.push_back(k + 2);
    }
    const auto files = model_files();
    ASSERT_GT(files.size(), 60u);
    int converted = 0, refused = 0;
    for (const auto& f : files) {
        const ToolModel m = io::load_model_file(f);
        const std::string hash = model_hash(m);
        // A model the engine refuses on this well (a continuous x/y gyro running through the
        // vertical top hole, from a format without the hybrid switch) must be refused alike
        // after conversion.
        std::string ref_error;
        PropagationResult ref;
        try {
            ref = run_on_well(m, s);
        } catch (const ModelError& e) {
            ref_error = e.what();
            ref_error = ref_error.substr(ref_error.find("term "));
        }
        for (const Format& fmt : kFormats) {
            SCOPED_TRACE(f + " -> " + fmt.name);
            std::string text;
            try {
                text = fmt.write(m);
            } catch (const Error& e) {
                // A refusal must say which field the format cannot hold.
                EXPECT_NE(std::string(e.what()).find("cannot hold"), std::string::npos) << e.what();
                ++refused;
                continue;
            }
            const ToolModel back = fmt.read(text);
            EXPECT_EQ(model_hash(back), hash) << canonical_model_text(m) << "\n---\n"
                                              << canonical_model_text(back);
            if (!ref_error.empty()) {
                try {
                    run_on_well(back, s);
                    ADD_FAILURE() << "converted model runs; the original was refused: " << ref_error;
                } catch (const ModelError& e) {
                    const std::string w = e.what();
                    EXPECT_EQ(w.substr(w.find("term ")), ref_error);
                }
                ++converted;
                continue;
            }
            const PropagationResult r = run_on_well(back, s);
            ASSERT_EQ(r.total.size(), ref.total.size());
            const std::size_t td = r.total.size() - 1;
            for (auto comp : {&CovarianceTable::nn, &CovarianceTable::ee, &CovarianceTable::vv,
                              &CovarianceTable::ne, &CovarianceTable::nv, &CovarianceTable::ev})
            {
                const double a = (r.total.*comp)[td], b = (ref.total.*comp)[td];
                // NaN == NaN here: the meaning is kept (the CLI refuses both alike).
                EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << a << " vs " << b;
            }
            ++converted;
        }
    }
    EXPECT_GT(converted, 2 * static_cast<int>(files.size()));
    RecordProperty("refused", refused);
}
