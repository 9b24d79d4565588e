#pragma once
// Text helpers of the generator's writers (the OSM XML export, the OSM XML a vector source becomes).
#include "lanemap/map/credit.hpp"

#include <string>

namespace lanemap::gen {

/// The five XML special characters as entities, for attribute values in either quote.
inline std::string xml_escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default: out += c;
        }
    }
    return out;
}

/// The map's credit as the text of an XML comment ("ATTRIBUTION, LICENSE"), which may not hold "--".
inline std::string credit_comment(const SourceCredit& c) {
    std::string t = c.license.empty() ? c.attribution : c.attribution + ", " + c.license;
    for (std::size_t i; (i = t.find("--")) != std::string::npos;) t.replace(i, 2, "- -");
    return t;
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace lanemap::gen
