#include "eou/io/yaml_document.hpp"

#include "eou/error.hpp"

#include <yaml-cpp/eventhandler.h>

#include <set>
#include <sstream>
#include <vector>

namespace eou::io {

namespace {

SourceLocation at(const std::string& name, const YAML::Mark& m) {
    return {name, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, ""};
}

void check_unique_keys(const YAML::Node& node, const std::string& name, int depth) {
    if (depth > 256) // deeper than any eou format; bounded recursion on hostile input
        throw InputError(at(name, node.Mark()), "YAML nesting deeper than 256 levels");
    if (node.IsMap()) {
        std::set<std::string> seen;
        for (const auto& kv : node) {
            if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second)
                throw InputError(at(name, kv.first.Mark()),
                                 "duplicate key '" + kv.first.Scalar() +
                                     "' in this mapping; expected each key once (a YAML reader "
                                     "would silently keep only one of the two values)");
            check_unique_keys(kv.second, name, depth + 1);
        }
    } else if (node.IsSequence()) {
        for (const auto& item : node) check_unique_keys(item, name, depth + 1);
    }
}

// Records where each document starts and whether it holds anything but one null. yaml-cpp
// 0.7 never consumes a ',' outside a flow collection: every further document then starts at
// the same mark, empty, and YAML::LoadAll loops for ever (and YAML::Load returns a null
// document as if the file were empty). A document that starts where the previous one started
// is that case, so the text is refused at the stuck character.
struct DocumentProbe : YAML::EventHandler {
    YAML::Mark start;      // where the document starts
    YAML::Mark first;      // its first node
    bool only_null = true; // nothing but one null node (an empty document)
    bool seen = false;
    void OnDocumentStart(const YAML::Mark& m) override {
        start = m;
        only_null = true;
        seen = false;
    }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m, false); }
    void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m, true); }
    void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  const std::string&) override {
        node(m, true);
    }
    void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {
        node(m, true);
    }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {
        node(m, true);
    }
    void OnMapEnd() override {}
    void node(const YAML::Mark& m, bool content) {
        if (!seen) first = m;
        seen = true;
        if (content) only_null = false;
    }
};

std::string describe_char(const std::string& text, int pos) {
    if (pos < 0 || static_cast<std::size_t>(pos) >= text.size()) return "end of input";
    const unsigned char c = static_cast<unsigned char>(text[static_cast<std::size_t>(pos)]);
    if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    static const char* hex = "0123456789abcdef";
    return std::string("byte 0x") + hex[c >> 4] + hex[c & 15];
}

// Walks the documents of `text` with the event parser (bounded: every document must start
// further on than the one before); throws InputError on a second non-empty document or on a
// character the parser cannot get past.
void check_documents(const std::string& text, const std::string& name) {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentProbe probe;
    int previous_pos = -1;
    for (std::size_t doc = 0; parser.HandleNextDocument(probe); ++doc) {
        if (probe.start.pos <= previous_pos)
            throw InputError(at(name, probe.start),
                             "unexpected " + describe_char(text, probe.start.pos) +
                                 " outside a flow collection; expected a YAML mapping of "
                                 "'key: value' lines (a ',' separates items only inside "
                                 "[ ] or { })");
        previous_pos = probe.start.pos;
        if (doc > 0 && !probe.only_null)
            throw InputError(at(name, probe.first),
                             "a second YAML document (after '---'); expected one document per "
                             "file");
    }
}

} // namespace

YAML::Node load_yaml_document(const std::string& text, const std::string& name) {
    check_documents(text, name);
    YAML::Node doc = YAML::Load(text); // the first document; check_documents vetted the rest
    check_unique_keys(doc, name, 0);
    return doc;
}

} // namespace eou::io
