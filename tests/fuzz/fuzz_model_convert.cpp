// libFuzzer target: model conversions (eou model convert). An IPM YAML model that loads is
// written in every format and read back; the model hash (everything that changes a covariance,
// model_hash.hpp) must survive each round trip. A writer may refuse a model with an eou::Error
// naming what its format cannot hold; a written file that does not load, or loads as a
// different model, is a finding.
#include "fuzz_common.hpp"

#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/ipm_yaml_writer.hpp"
#include "eou/io/iscwsa_json.hpp"
#include "eou/model_hash.hpp"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    eou::ToolModel m;
    try {
        m = eou::io::load_ipm_yaml_string(eou::fuzz::as_text(data, size), "fuzz.yaml");
    } catch (const eou::Error &) {
        return 0;
    }
    const std::string h = eou::model_hash(m);
    auto round_trip = [&](auto write, auto load) {
        std::string text;
        try {
            text = write(m);
        } catch (const eou::Error &) {
            return; // refused, naming the field
        }
        eou::ToolModel back;
        try {
            back = load(text);
        } catch (const eou::Error &) {
            __builtin_trap(); // eou wrote a file it cannot read
        }
        if (eou::model_hash(back) != h) __builtin_trap();
    };
    round_trip([](const eou::ToolModel &x) { return eou::io::write_ipm_yaml(x); },
               [](const std::string &t) { return eou::io::load_ipm_yaml_string(t, "back.yaml"); });
    round_trip([](const eou::ToolModel &x) { return eou::io::write_iscwsa_json(x); },
               [](const std::string &t) { return eou::io::load_iscwsa_json_string(t, "back.json"); });
    round_trip([](const eou::ToolModel &x) { return eou::io::write_compass_ipm(x); },
               [](const std::string &t) { return eou::io::load_compass_ipm_string(t, "back.ipm"); });
    return 0;
}
