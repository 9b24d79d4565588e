#include "lanemap/map/layer_styles.hpp"

#include "lanemap/map/store.hpp"

#include <string>
#include <utility>
#include <vector>

namespace lanemap {
namespace {

constexpr const char* kWhite = "245,245,245,255";
constexpr const char* kYellow = "245,200,0,255";
constexpr const char* kGrey = "215,215,215,255";

std::string option(const char* name, const std::string& value) {
    return "<Option type=\"QString\" name=\"" + std::string(name) + "\" value=\"" + value + "\"/>";
}

/// One SimpleLine symbol layer: width, offset and dashes (`dash` "on;off", used when `dashed`) in
/// `unit` (QGIS's MM, or RenderMetersInMapUnits for metres on the ground); QGIS's offset is positive to
/// the right of the line's direction (checked by rendering one).
std::string simple_line(const char* color, double width, bool dashed, double offset, const char* unit, const char* join, const char* dash) {
    std::string s = "<layer class=\"SimpleLine\" enabled=\"1\" locked=\"0\" pass=\"0\"><Option type=\"Map\">";
    s += option("line_color", color);
    s += option("line_width", std::to_string(width));
    s += option("line_width_unit", unit);
    s += option("line_style", "solid");
    s += option("capstyle", "flat");
    s += option("joinstyle", join);
    s += option("offset", std::to_string(offset));
    s += option("offset_unit", unit);
    s += option("use_custom_dash", dashed ? "1" : "0");
    s += option("customdash", dash);
    s += option("customdash_unit", unit);
    s += "</Option></layer>";
    return s;
}

/// A line on the screen: width and offset in mm, 2.5 mm dashes or none.
std::string line_layer(const char* color, double width_mm, bool dashed, double offset_mm = 0) {
    return simple_line(color, width_mm, dashed, offset_mm, "MM", "round", "2.5;2.5");
}

/// Paint of a known size, drawn at its size at every zoom (QGIS's "meters at scale"): width, offset
/// and `dash` ("on;off", or empty for solid) in metres on the ground.
std::string ground_line_layer(const char* color, double width_m, const std::string& dash, double offset_m = 0) {
    return simple_line(color, width_m, !dash.empty(), offset_m, "RenderMetersInMapUnits", "miter", dash.empty() ? "1;1" : dash.c_str());
}

/// A SimpleMarker of `shape` (QGIS's names: arrow, circle, square, ...), rotated by the field
/// `angle_field` (degrees clockwise from north, as QGIS turns markers) when given.
std::string marker_layer(const char* shape, const char* color, double size_mm, const char* angle_field) {
    std::string s = "<layer class=\"SimpleMarker\" enabled=\"1\" locked=\"0\" pass=\"0\"><Option type=\"Map\">";
    s += option("name", shape);
    s += option("color", color);
    s += option("outline_color", "40,40,40,255");
    s += option("outline_width", "0.2");
    s += option("outline_width_unit", "MM");
    s += option("size", std::to_string(size_mm));
    s += option("size_unit", "MM");
    s += option("angle", "0");
    s += "</Option>";
    if (angle_field) {
        // A field-based property (QgsProperty type 2) of the symbol layer's "angle".
        s += "<data_defined_properties><Option type=\"Map\">" + option("name", "") +
             "<Option type=\"Map\" name=\"properties\"><Option type=\"Map\" name=\"angle\">"
             "<Option type=\"bool\" name=\"active\" value=\"true\"/>" + option("field", angle_field) +
             "<Option type=\"int\" name=\"type\" value=\"2\"/></Option></Option>" + option("type", "collection") + "</Option></data_defined_properties>";
    }
    return s + "</layer>";
}

std::string symbol(const char* type, int index, const std::vector<std::string>& layers) {
    std::string s = "<symbol type=\"" + std::string(type) + "\" name=\"" + std::to_string(index) + "\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\">";
    for (const auto& l : layers) s += l;
    return s + "</symbol>";
}

std::string xml_attr(std::string v) {
    std::string out;
    for (const char c : v) {
        if (c == '"') out += "&quot;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '&') out += "&amp;";
        else out += c;
    }
    return out;
}

std::string document(const std::string& renderer) {
    return "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>\n<qgis version=\"3.22.16-Białowieża\" styleCategories=\"Symbology\">" +
           renderer + "<blendMode>0</blendMode><featureBlendMode>0</featureBlendMode><layerOpacity>1</layerOpacity></qgis>\n";
}

/// A rule-based renderer of (label, filter expression, symbol layers) rules; `type` the symbols' kind
/// (line, marker, fill).
std::string rule_renderer(const std::vector<std::pair<std::string, std::pair<std::string, std::vector<std::string>>>>& rules, const char* type = "line") {
    std::string r = "<renderer-v2 type=\"RuleRenderer\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\"><rules key=\"root\">";
    std::string symbols = "<symbols>";
    int i = 0;
    for (const auto& [label, rule] : rules) {
        r += "<rule key=\"r" + std::to_string(i) + "\" symbol=\"" + std::to_string(i) + "\" label=\"" + xml_attr(label) + "\" filter=\"" + xml_attr(rule.first) + "\"/>";
        symbols += symbol(type, i, rule.second);
        ++i;
    }
    return r + "</rules>" + symbols + "</symbols></renderer-v2>";
}

} // namespace

std::string markings_qml() {
    std::vector<std::pair<std::string, std::pair<std::string, std::vector<std::string>>>> rules;
    // In the paint's own colour (markings.colour: yellow where the country's rules say so), white lane
    // lines a shade greyer than the edges to tell them apart.
    struct Paint {
        const char* kind;
        const char* colour;
        const char* rgb;
    };
    for (const auto& [kind_name, colour, color] : {Paint{"border", "white", kWhite}, Paint{"middle", "white", kGrey}, Paint{"border", "yellow", kYellow},
                                             Paint{"middle", "yellow", kYellow}}) {
        const std::string kind = std::string(kind_name) + (std::string(colour) == "yellow" ? " yellow" : "");
        const std::string k = std::string("\"marking\" = '") + kind_name + "' AND \"colour\" = '" + colour + "'";
        const double w = 0.5, o = 0.35; // a line's width; half the distance of a double line's two
        rules.push_back({std::string(kind) + " solid", {k + " AND \"style\" = 'solid'", {line_layer(color, w, false)}}});
        rules.push_back({std::string(kind) + " dashed", {k + " AND \"style\" = 'dashed'", {line_layer(color, w, true)}}});
        // Two lines: the left one (negative offset) first, as the style names them.
        rules.push_back({std::string(kind) + " double solid", {k + " AND \"style\" = 'double_solid'", {line_layer(color, w * 0.6, false, -o), line_layer(color, w * 0.6, false, o)}}});
        rules.push_back({std::string(kind) + " solid | dashed", {k + " AND \"style\" = 'solid_dashed'", {line_layer(color, w * 0.6, false, -o), line_layer(color, w * 0.6, true, o)}}});
        rules.push_back({std::string(kind) + " dashed | solid", {k + " AND \"style\" = 'dashed_solid'", {line_layer(color, w * 0.6, true, -o), line_layer(color, w * 0.6, false, o)}}});
    }
    rules.push_back({"edge without paint", {"\"style\" = 'none'", {line_layer("150,150,150,255", 0.2, true)}}});
    return document(rule_renderer(rules));
}

std::string roads_qml() {
    return document(rule_renderer({{"road centreline", {"TRUE", {line_layer("120,120,120,200", 0.25, false)}}}}));
}

std::string junctions_qml() {
    std::string r = "<renderer-v2 type=\"categorizedSymbol\" attr=\"review_status\" symbollevels=\"0\" enableorderby=\"0\" forceraster=\"0\"><categories>";
    const std::vector<std::pair<const char*, const char*>> cats = {{"unreviewed", "240,170,40"}, {"needs_fix", "230,60,60"}, {"reviewed", "60,200,90"}};
    std::string symbols = "<symbols>";
    int i = 0;
    for (const auto& [status, rgb] : cats) {
        r += "<category render=\"true\" symbol=\"" + std::to_string(i) + "\" value=\"" + status + "\" label=\"" + status + "\"/>";
        symbols += "<symbol type=\"fill\" name=\"" + std::to_string(i) + "\" alpha=\"1\" clip_to_extent=\"1\" force_rhr=\"0\"><layer class=\"SimpleFill\" enabled=\"1\" locked=\"0\" pass=\"0\"><Option type=\"Map\">" +
                   option("color", std::string(rgb) + ",90") + option("style", "solid") + option("outline_color", std::string(rgb) + ",255") +
                   option("outline_style", "solid") + option("outline_width", "0.3") + option("outline_width_unit", "MM") + "</Option></layer></symbol>";
        ++i;
    }
    return document(r + "</categories>" + symbols + "</symbols></renderer-v2>");
}

std::string transverse_qml() {
    // The paint at its size on the ground: a stop line 0.5 m wide, a give-way line of 0.5 m dashes;
    // a zebra's stripes (0.5 m on, 0.5 m off, along the line across the road) over a 3 m band; a
    // signalled crossing's two lines at the band's edges. The line runs left to right looking along
    // the road, so QGIS's positive offset (to the line's right) is towards the traffic.
    return document(rule_renderer({
        {"stop line", {"\"kind\" = 'stop_line'", {ground_line_layer(kWhite, 0.5, "")}}},
        {"give-way line", {"\"kind\" = 'give_way_line'", {ground_line_layer(kWhite, 0.5, "0.5;0.5")}}},
        {"zebra crossing", {"\"kind\" = 'crossing' AND \"style\" = 'zebra'", {ground_line_layer(kWhite, 3.0, "0.5;0.5")}}},
        {"crossing at signals", {"\"kind\" = 'crossing' AND \"style\" = 'lines'", {ground_line_layer(kWhite, 0.3, "", -1.5), ground_line_layer(kWhite, 0.3, "", 1.5)}}},
        {"other crossing", {"\"kind\" = 'crossing' AND \"style\" NOT IN ('zebra', 'lines')", {ground_line_layer(kWhite, 0.3, "0.3;0.3")}}},
    }));
}

std::string symbols_qml() {
    // Arrows point the way the traffic drives (bearing_deg, clockwise from north as QGIS turns
    // markers); bus lane text and cycle symbols as marks of their own colour.
    return document(rule_renderer({
                                      {"turn arrow", {"\"kind\" = 'arrow'", {marker_layer("arrow", kWhite, 3.0, "bearing_deg")}}},
                                      {"bus lane", {"\"kind\" = 'bus'", {marker_layer("square", "200,40,40,255", 2.5, nullptr)}}},
                                      {"cycle lane", {"\"kind\" = 'bicycle'", {marker_layer("circle", "40,120,220,255", 2.5, nullptr)}}},
                                  },
                                  "marker"));
}

void write_default_layer_styles(Store& store) {
    store.set_default_layer_style("markings", "geom", markings_qml(), "lanemap: lines as painted (white or yellow; dashed, double, mixed)");
    store.set_default_layer_style("junctions", "geom", junctions_qml(), "lanemap: junction areas by review status");
    store.set_default_layer_style("roads", "geom", roads_qml(), "lanemap: the source's road centrelines");
    store.set_default_layer_style("transverse_markings", "geom", transverse_qml(), "lanemap: stop and give-way lines, crossings, at their size on the ground");
    store.set_default_layer_style("surface_symbols", "geom", symbols_qml(), "lanemap: turn arrows along the traffic, bus and cycle lane symbols");
}

} // namespace lanemap
