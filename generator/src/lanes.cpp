#include "lanemap/generator/lanes.hpp"

#include "lanemap/generator/highway_defaults.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace lanemap::gen {
namespace {

enum class Side { left, right };

/// A lane being built, with what the markings need to know about it.
struct Slot {
    Lane lane;
    bool can_left = true;  ///< may change to the lane on its own left (change:lanes)
    bool can_right = true; ///< ... on its own right
    bool change_tagged = false;
    bool advisory = false; ///< a bicycle lane with an advisory (dashed) line
};

/// Context shared by the steps of one interpretation.
struct Ctx {
    const Tags& t;
    DrivingSide side;
    Warnings& w;
    const HighwayDefaults& def;

    std::optional<std::string_view> get(const std::string& key) const { return t.get(key); }

    std::optional<int> count(const std::string& key) const {
        auto v = t.get(key);
        if (!v) return std::nullopt;
        auto n = parse_count(*v);
        if (!n) w.add(key + ": malformed value", std::string(*v) + " (ignored)");
        return n;
    }

    std::optional<double> width(const std::string& key) const {
        auto v = t.get(key);
        if (!v) return std::nullopt;
        auto m = parse_width(*v);
        if (!m) w.add(key + ": malformed value", std::string(*v) + " (ignored)");
        return m;
    }
};

const char* side_name(Side s) { return s == Side::left ? "left" : "right"; }

/// The first of key:side, key:both, key that is set.
std::optional<std::string_view> sided(const Ctx& c, const std::string& key, Side s) {
    if (auto v = c.get(key + ":" + side_name(s))) return v;
    if (auto v = c.get(key + ":both")) return v;
    return c.get(key);
}

int parse_oneway(const Ctx& c, bool& reversible) {
    reversible = false;
    const bool implied = c.t.is("junction", "roundabout") || c.t.is("junction", "circular") || c.def.implied_oneway;
    auto v = c.get("oneway");
    if (!v) return implied ? 1 : 0;
    if (*v == "yes" || *v == "true" || *v == "1") return 1;
    if (*v == "-1" || *v == "reverse") return -1;
    if (*v == "no" || *v == "false" || *v == "0") return 0;
    if (*v == "reversible" || *v == "alternating") {
        reversible = true;
        return 1;
    }
    c.w.add("oneway: unknown value", std::string(*v) + " (taken as " + (implied ? "yes" : "no") + ")");
    return implied ? 1 : 0;
}

/// Direction of traffic on one side of the carriageway.
Direction side_direction(int oneway, DrivingSide ds, Side s) {
    if (oneway == 1) return Direction::forward;
    if (oneway == -1) return Direction::backward;
    const bool left_is_backward = ds == DrivingSide::right;
    return (s == Side::left) == left_is_backward ? Direction::backward : Direction::forward;
}

/// The side on which traffic against the way drives (where a contraflow lane of a one-way road lies);
/// on a road one-way against the way (oneway=-1), the other side.
Side oncoming_side(DrivingSide ds, int oneway) {
    const bool left = (ds == DrivingSide::right) == (oneway != -1);
    return left ? Side::left : Side::right;
}

/// Bus lanes of the busway scheme on one side: `busway:SIDE|both=lane|opposite_lane`, and plain
/// `busway=lane` (both sides) or the deprecated `busway=opposite_lane` (the oncoming side only).
/// `contraflow` is set where the lane runs against a one-way road's traffic.
bool busway_on(const Ctx& c, int oneway, Side s, bool& contraflow) {
    contraflow = false;
    auto v = c.get(std::string("busway:") + side_name(s));
    if (!v) v = c.get("busway:both");
    if (v) {
        if (*v != "lane" && *v != "opposite_lane") return false;
        contraflow = oneway != 0 && *v == "opposite_lane" && s == oncoming_side(c.side, oneway);
        return true;
    }
    v = c.get("busway");
    if (!v) return false;
    if (*v == "lane") return true;
    if (*v != "opposite_lane" || s != oncoming_side(c.side, oneway)) return false;
    contraflow = oneway != 0;
    return true;
}

/// Indices into `motor` of the lanes of one direction, listed as that direction's own
/// left-to-right (so backward lanes come reversed against the frame).
std::vector<std::size_t> group(const std::vector<Slot>& motor, Direction d) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < motor.size(); ++i) {
        if (motor[i].lane.direction == d) idx.push_back(i);
    }
    if (d == Direction::backward) std::reverse(idx.begin(), idx.end());
    return idx;
}

/// Applies a per-lane tag (`base`, `base:forward`, `base:backward`) entry by entry.
template <typename Fn>
void per_lane(const Ctx& c, std::vector<Slot>& motor, int oneway, const std::string& base, Fn&& fn) {
    auto apply = [&](const std::string& key, std::vector<std::size_t> idx) {
        auto v = c.get(key);
        if (!v) return;
        const auto parts = split_lanes(*v);
        if (parts.size() != idx.size()) {
            c.w.add(base + ": wrong number of lanes",
                    key + "=" + std::string(*v) + " lists " + std::to_string(parts.size()) + " for " +
                        std::to_string(idx.size()) + " lanes (ignored)");
            return;
        }
        for (std::size_t k = 0; k < idx.size(); ++k) fn(motor[idx[k]], parts[k], key);
    };
    if (oneway != 0) {
        // On a one-way road the plain key covers the lanes in the direction of traffic.
        const Direction d = oneway == 1 ? Direction::forward : Direction::backward;
        apply(base, group(motor, d));
    } else {
        std::vector<std::size_t> all(motor.size());
        std::iota(all.begin(), all.end(), 0);
        apply(base, all);
    }
    apply(base + ":forward", group(motor, Direction::forward));
    apply(base + ":backward", group(motor, Direction::backward));
}

/// Motor lane counts by direction, from lanes/lanes:forward/lanes:backward/lanes:both_ways.
struct Counts {
    int forward = 0, backward = 0, both = 0;
};

Counts motor_counts(const Ctx& c, int oneway, int bus_left, int bus_right, int bus_contra) {
    Counts n;
    auto lanes = c.count("lanes");
    if (lanes && *lanes == 0) {
        c.w.add("lanes: zero", "lanes=0 (ignored)");
        lanes.reset();
    }
    auto lf = c.count("lanes:forward");
    auto lb = c.count("lanes:backward");
    int both_counted = 0; // the part of n.both that `lanes` includes
    if (auto lbw = c.count("lanes:both_ways")) {
        if (*lbw <= 1) n.both = both_counted = *lbw;
        else c.w.add("lanes:both_ways: more than one", std::to_string(*lbw) + " (ignored)");
    } else if (oneway == 0 && c.t.is("centre_turn_lane", "yes")) {
        n.both = 1; // the legacy tag describes a lane that `lanes` did not count
    }
    const Direction left_dir = side_direction(oneway, c.side, Side::left);
    const int bus_fwd = (left_dir == Direction::forward ? bus_left : 0) +
                        (side_direction(oneway, c.side, Side::right) == Direction::forward ? bus_right : 0);
    const int bus_bwd = bus_left + bus_right - bus_fwd;

    if (oneway != 0) {
        // Explicit lanes:backward on a one-way road is a contraflow lane (usually for buses), as is a
        // contraflow busway (busway=opposite_lane), which `lanes` counts.
        const int contra = lb ? *lb : bus_contra;
        int f = 0;
        if (lf) f = *lf;
        else if (lanes) f = *lanes - contra - both_counted;
        else f = c.def.oneway_lanes + bus_left + bus_right - bus_contra;
        if (lanes && lf && *lf + contra + both_counted != *lanes) {
            c.w.add("lanes: inconsistent", "lanes=" + std::to_string(*lanes) + " but lanes:forward=" +
                                               std::to_string(*lf) + " (lanes:forward used)");
        }
        if (f < 1) {
            c.w.add("lanes: inconsistent", "no lane left in the direction of traffic (default used)");
            f = c.def.oneway_lanes;
        }
        n.forward = f;
        n.backward = contra;
        if (oneway == -1) std::swap(n.forward, n.backward);
        return n;
    }

    if (lf && lb) {
        n.forward = *lf;
        n.backward = *lb;
        if (lanes && *lanes != n.forward + n.backward + both_counted) {
            c.w.add("lanes: inconsistent", "lanes=" + std::to_string(*lanes) + " but lanes:forward+backward+both_ways=" +
                                               std::to_string(n.forward + n.backward + both_counted) +
                                               " (directional counts used)");
        }
    } else if (lanes && (lf || lb)) {
        const int given = lf ? *lf : *lb;
        int rest = *lanes - both_counted - given;
        if (rest < 0) {
            c.w.add("lanes: inconsistent", "lanes=" + std::to_string(*lanes) + " is less than its parts (other direction taken as 1)");
            rest = 1;
        }
        n.forward = lf ? given : rest;
        n.backward = lf ? rest : given;
    } else if (lanes) {
        const int general = *lanes - both_counted - bus_left - bus_right;
        if (general <= 1 && n.both == 0 && bus_left + bus_right == 0) {
            n.both = 1; // a single lane shared by both directions
        } else {
            const int g = std::max(general, 0);
            // An odd lane goes to the forward direction, as osm2lanes does.
            n.forward = (g + 1) / 2 + bus_fwd;
            n.backward = g / 2 + bus_bwd;
        }
    } else if (lf || lb) {
        n.forward = lf ? *lf : 1;
        n.backward = lb ? *lb : 1;
    } else if (c.def.two_way_lanes == 1 && n.both == 0 && bus_left + bus_right == 0) {
        n.both = 1;
    } else {
        const int g = c.def.two_way_lanes;
        n.forward = (g + 1) / 2 + bus_fwd;
        n.backward = g / 2 + bus_bwd;
    }
    if (n.forward + n.backward + n.both == 0) n.both = 1;
    return n;
}

/// The motor lanes in frame order: the side the driving rule puts the other direction on first.
std::vector<Slot> motor_lanes(const Counts& n, DrivingSide ds, double width) {
    std::vector<Slot> out;
    auto push = [&](Direction d, int k) {
        for (int i = 0; i < k; ++i) out.push_back(Slot{Lane{LaneType::travel, d, width}});
    };
    const bool right = ds == DrivingSide::right;
    push(right ? Direction::backward : Direction::forward, right ? n.backward : n.forward);
    push(Direction::both, n.both);
    push(right ? Direction::forward : Direction::backward, right ? n.forward : n.backward);
    return out;
}

/// Kerb-side lane of one direction: the frame-outermost of its group.
std::optional<std::size_t> kerb_lane(const std::vector<Slot>& motor, Direction d, DrivingSide ds, int k) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < motor.size(); ++i) {
        if (motor[i].lane.direction == d) idx.push_back(i);
    }
    if (idx.empty()) return std::nullopt;
    // Forward traffic keeps to the driving side, so its kerb is on that side of the frame.
    const bool kerb_right = (d == Direction::forward) == (ds == DrivingSide::right);
    if (static_cast<std::size_t>(k) >= idx.size()) return std::nullopt;
    return kerb_right ? idx[idx.size() - 1 - k] : idx[k];
}

/// Bicycle lanes that per-lane lists place among the motor lanes (`bicycle:lanes[:forward|:backward]`
/// with `designated` on a lane closed to vehicles by `vehicle:lanes`/`motor_vehicle:lanes` = no, or
/// marked `lane` in `cycleway:lanes`): `lanes` does not count them, so such a list has one entry more
/// than the motor lanes for each of them. They are inserted where the list has them; the directions
/// that got one are returned (their side's `cycleway=lane` is that lane, not another at the kerb).
std::vector<Direction> insert_listed_bicycle_lanes(const Ctx& c, std::vector<Slot>& motor, int oneway) {
    std::vector<Direction> got;
    std::vector<std::pair<std::string, Direction>> groups{{":forward", Direction::forward}, {":backward", Direction::backward}};
    if (oneway != 0) groups.insert(groups.begin(), {"", oneway == 1 ? Direction::forward : Direction::backward});
    for (const auto& group_key : groups) {
        // Plain variables: clang's lambdas do not capture structured bindings.
        const std::string& suffix = group_key.first;
        const Direction d = group_key.second;
        const auto bl = c.get("bicycle:lanes" + suffix);
        if (!bl) continue;
        const auto bikes = split_lanes(*bl);
        const auto idx = group(motor, d);
        if (idx.empty() || bikes.size() <= idx.size()) continue;
        auto list = [&](const std::string& key) {
            const auto v = c.get(key + suffix);
            auto parts = v ? split_lanes(*v) : std::vector<std::string_view>{};
            if (parts.size() != bikes.size()) parts.clear();
            return parts;
        };
        auto vehicle = list("vehicle:lanes");
        if (vehicle.empty()) vehicle = list("motor_vehicle:lanes");
        const auto cycleway = list("cycleway:lanes");
        std::vector<char> bike(bikes.size(), 0);
        std::size_t k = 0;
        for (std::size_t i = 0; i < bikes.size(); ++i) {
            bike[i] = bikes[i] == "designated" &&
                      ((!vehicle.empty() && vehicle[i] == "no") || (!cycleway.empty() && cycleway[i] == "lane"));
            k += bike[i] ? 1 : 0;
        }
        if (k != bikes.size() - idx.size()) {
            c.w.add("bicycle:lanes: wrong number of lanes",
                    "bicycle:lanes" + suffix + " lists " + std::to_string(bikes.size()) + " for " +
                        std::to_string(idx.size()) + " lanes and " + std::to_string(k) + " bicycle lanes (ignored)");
            continue;
        }
        // The group's own left-to-right order with the bicycle lanes in; back into frame order (a
        // backward group runs reversed) over the group's place, which is one run of the frame.
        std::vector<Slot> own;
        std::size_t m = 0;
        for (std::size_t i = 0; i < bikes.size(); ++i) {
            own.push_back(bike[i] ? Slot{Lane{LaneType::bicycle, d, 1.5}} : motor[idx[m++]]);
        }
        if (d == Direction::backward) std::reverse(own.begin(), own.end());
        const auto [lo, hi] = std::minmax_element(idx.begin(), idx.end());
        motor.erase(motor.begin() + static_cast<std::ptrdiff_t>(*lo), motor.begin() + static_cast<std::ptrdiff_t>(*hi) + 1);
        motor.insert(motor.begin() + static_cast<std::ptrdiff_t>(*lo), own.begin(), own.end());
        got.push_back(d);
    }
    return got;
}

void designate_bus(const Ctx& c, std::vector<Slot>& motor, int oneway, bool bus_left, bool bus_right) {
    if (motor.empty()) return;
    // The busway scheme's lanes are the outermost lanes that carry traffic.
    auto outer = [&](bool from_left) -> Slot* {
        for (std::size_t k = 0; k < motor.size(); ++k) {
            Slot& s = motor[from_left ? k : motor.size() - 1 - k];
            if (is_motor(s.lane.type)) return &s;
        }
        return nullptr;
    };
    if (Slot* s = bus_left ? outer(true) : nullptr) s->lane.type = LaneType::bus;
    if (Slot* s = bus_right ? outer(false) : nullptr) s->lane.type = LaneType::bus;
    // Per lane: `designated` is a bus lane; a lane closed to general traffic (access:lanes,
    // vehicle:lanes or motor_vehicle:lanes = no) that buses may use (yes) is one too.
    std::vector<char> closed(motor.size(), 0), bus_may(motor.size(), 0);
    auto at = [&](const Slot& s) { return static_cast<std::size_t>(&s - motor.data()); };
    for (const char* base : {"access:lanes", "vehicle:lanes", "motor_vehicle:lanes"}) {
        per_lane(c, motor, oneway, base, [&](Slot& s, std::string_view v, const std::string&) {
            if (v == "no") closed[at(s)] = 1;
        });
    }
    for (const char* base : {"bus:lanes", "psv:lanes"}) {
        per_lane(c, motor, oneway, base, [&](Slot& s, std::string_view v, const std::string&) {
            if (v == "designated") s.lane.type = LaneType::bus;
            if (v == "designated" || v == "yes") bus_may[at(s)] = 1;
        });
    }
    for (std::size_t i = 0; i < motor.size(); ++i) {
        if (closed[i] && bus_may[i] && motor[i].lane.type == LaneType::travel) motor[i].lane.type = LaneType::bus;
    }
    // lanes:bus / lanes:psv say how many bus lanes a direction has; where the per-lane tags did not
    // already name that many, the kerb-most lanes make up the rest.
    for (const char* base : {"lanes:bus", "lanes:psv"}) {
        auto mark = [&](const std::string& key, Direction d) {
            const auto k = c.count(key);
            if (!k) return;
            int have = 0;
            for (const auto& s : motor) have += s.lane.direction == d && s.lane.type == LaneType::bus ? 1 : 0;
            for (int i = 0; have < *k; ++i) {
                const auto kerb = kerb_lane(motor, d, c.side, i);
                if (!kerb) break;
                if (motor[*kerb].lane.type == LaneType::travel) motor[*kerb].lane.type = LaneType::bus, ++have;
            }
        };
        if (oneway != 0) mark(base, oneway == 1 ? Direction::forward : Direction::backward);
        mark(std::string(base) + ":forward", Direction::forward);
        mark(std::string(base) + ":backward", Direction::backward);
    }
}

void apply_change_lanes(const Ctx& c, std::vector<Slot>& motor, int oneway) {
    per_lane(c, motor, oneway, "change:lanes", [&](Slot& s, std::string_view v, const std::string& key) {
        s.change_tagged = true;
        if (v == "yes" || v.empty()) s.can_left = s.can_right = true;
        else if (v == "no") s.can_left = s.can_right = false;
        else if (v == "not_left" || v == "only_right") s.can_left = false, s.can_right = true;
        else if (v == "not_right" || v == "only_left") s.can_left = true, s.can_right = false;
        else c.w.add("change:lanes: unknown value", key + "=" + std::string(v) + " (ignored)");
    });
}

/// One lane's turn:lanes entry, its known parts kept in the order given ("left;through"); "none" and an
/// empty entry mean no arrow. Unknown parts are dropped with a warning.
std::string read_turn(const Ctx& c, std::string_view v, const std::string& key) {
    static constexpr std::string_view kTurns[] = {"left", "slight_left", "sharp_left", "through", "right", "slight_right",
                                                  "sharp_right", "reverse", "merge_to_left", "merge_to_right", "slide_left", "slide_right"};
    std::string out;
    std::size_t at = 0;
    while (at <= v.size()) {
        const std::size_t end = std::min(v.find(';', at), v.size());
        const std::string_view part = trim(v.substr(at, end - at));
        at = end + 1;
        if (part.empty() || part == "none") continue;
        if (std::find(std::begin(kTurns), std::end(kTurns), part) == std::end(kTurns)) {
            c.w.add("turn:lanes: unknown value", key + "=" + std::string(v) + " ('" + std::string(part) + "' ignored)");
            continue;
        }
        out += (out.empty() ? "" : ";") + std::string(part);
    }
    return out;
}

/// turn:lanes (and its :forward/:backward forms), then turn / turn:forward / turn:backward for the
/// lanes of a direction that no per-lane list named.
void apply_turn_lanes(const Ctx& c, std::vector<Slot>& motor, int oneway) {
    std::vector<bool> listed(motor.size(), false);
    per_lane(c, motor, oneway, "turn:lanes", [&](Slot& s, std::string_view v, const std::string& key) {
        s.lane.turn = read_turn(c, v, key);
        listed[static_cast<std::size_t>(&s - motor.data())] = true;
    });
    for (std::size_t i = 0; i < motor.size(); ++i) {
        const Direction d = motor[i].lane.direction;
        if (listed[i] || d == Direction::both) continue;
        const std::string key = std::string("turn:") + (d == Direction::forward ? "forward" : "backward");
        auto v = c.get(key);
        std::string used = key;
        if (!v && (oneway == 0 || (oneway == 1) == (d == Direction::forward))) v = c.get("turn"), used = "turn";
        if (v) motor[i].lane.turn = read_turn(c, *v, used);
    }
}

void apply_lane_widths(const Ctx& c, std::vector<Slot>& motor, int oneway, bool& any) {
    per_lane(c, motor, oneway, "width:lanes", [&](Slot& s, std::string_view v, const std::string& key) {
        if (v.empty()) return;
        if (auto m = parse_width(v)) {
            s.lane.width = *m;
            any = true;
        } else {
            c.w.add("width:lanes: malformed value", key + "=" + std::string(v) + " (ignored)");
        }
    });
}

/// Bicycle, parking and shoulder lanes on one side, kerb outward last: [shoulder][parking][bicycle].
std::vector<Slot> side_lanes(const Ctx& c, int oneway, Side s, const std::vector<Direction>& listed_bicycle) {
    std::vector<Slot> out; // from the carriageway's edge inward
    const Direction dir = side_direction(oneway, c.side, s);
    const std::string sn = side_name(s);

    // Shoulder.
    bool shoulder = false;
    if (auto v = c.get("shoulder:" + sn)) shoulder = *v == "yes";
    else if (auto b = c.get("shoulder:both")) shoulder = *b == "yes";
    else if (auto v2 = c.get("shoulder")) shoulder = *v2 == "yes" || *v2 == "both" || *v2 == sn;
    if (shoulder) {
        double w = c.def.shoulder_width;
        if (auto m = c.width("shoulder:" + sn + ":width")) w = *m;
        else if (auto m2 = c.width("shoulder:width")) w = *m2;
        out.push_back(Slot{Lane{LaneType::shoulder, dir, w}});
    }

    // Parking on the carriageway: the old parking:lane:* scheme and the newer parking:*.
    std::optional<std::string> orientation;
    if (auto v = sided(c, "parking:lane", s)) {
        if (*v == "parallel" || *v == "diagonal" || *v == "perpendicular" || *v == "marked") {
            orientation = std::string(*v == "marked" ? "parallel" : *v);
        }
    } else if (auto n = sided(c, "parking", s)) {
        if (*n == "lane") {
            auto ov = c.get("parking:" + sn + ":orientation");
            if (!ov) ov = c.get("parking:both:orientation");
            orientation = std::string(ov ? *ov : "parallel");
        }
    }
    if (orientation) {
        double w = *orientation == "diagonal" ? 4.5 : *orientation == "perpendicular" ? 5.0 : 2.2;
        if (auto m = c.width("parking:lane:" + sn + ":width")) w = *m;
        else if (auto m2 = c.width("parking:" + sn + ":width")) w = *m2;
        out.push_back(Slot{Lane{LaneType::parking, dir, w}});
    }

    // Painted bicycle lane.
    bool lane = false;
    bool opposite = false;
    if (auto v = c.get("cycleway:" + sn)) {
        lane = *v == "lane" || *v == "opposite_lane";
        opposite = *v == "opposite_lane";
    } else if (auto b = c.get("cycleway:both")) {
        lane = *b == "lane";
    } else if (auto p = c.get("cycleway")) {
        if (*p == "lane") lane = true;
        // A contraflow lane lies where the other direction would drive.
        if (*p == "opposite_lane" && oneway != 0 && s == oncoming_side(c.side, oneway)) {
            lane = opposite = true;
        }
    }
    // A bicycle lane the per-lane lists put among the motor lanes of this side's direction is the one
    // `cycleway` speaks of.
    if (std::find(listed_bicycle.begin(), listed_bicycle.end(), dir) != listed_bicycle.end()) lane = false;
    if (lane) {
        Direction bdir = dir;
        const bool contraflow_side = s == oncoming_side(c.side, oneway);
        if (oneway != 0 && (opposite || (contraflow_side && c.t.is("oneway:bicycle", "no")))) {
            bdir = oneway == 1 ? Direction::backward : Direction::forward;
        }
        auto ow = c.get("cycleway:" + sn + ":oneway");
        if (ow && *ow == "no") bdir = Direction::both;
        else if (ow && *ow == "-1") bdir = Direction::backward;
        double w = 1.5;
        if (auto m = c.width("cycleway:" + sn + ":width")) w = *m;
        else if (auto m2 = c.width("cycleway:both:width")) w = *m2;
        else if (auto m3 = c.width("cycleway:width")) w = *m3;
        Slot slot{Lane{LaneType::bicycle, bdir, w}};
        auto kind = c.get("cycleway:" + sn + ":lane");
        if (!kind) kind = c.get("cycleway:lane");
        slot.advisory = kind && (*kind == "advisory" || *kind == "pictogram");
        out.push_back(slot);
    }
    return out;
}

/// Scales the lanes to a tagged carriageway width.
void apply_carriageway_width(const Ctx& c, std::vector<Slot>& lanes, bool lane_widths_tagged) {
    if (lane_widths_tagged) return; // width:lanes is the more specific statement
    std::optional<double> w = c.width("width:carriageway");
    if (!w) w = c.width("width");
    if (!w) w = c.width("est_width");
    if (!w) return;
    double motor = 0.0, fixed = 0.0;
    int nmotor = 0;
    for (const auto& s : lanes) {
        if (is_motor(s.lane.type)) motor += s.lane.width, ++nmotor;
        else fixed += s.lane.width;
    }
    if (nmotor > 0 && *w - fixed >= 1.5 * nmotor) {
        const double k = (*w - fixed) / motor;
        for (auto& s : lanes) {
            if (is_motor(s.lane.type)) s.lane.width *= k;
        }
        return;
    }
    c.w.add("width: narrower than its lanes", "width=" + std::to_string(*w) + " m (lanes scaled to fit)");
    const double k = *w / (motor + fixed);
    for (auto& s : lanes) s.lane.width *= k;
}

/// Offset of the OSM line from the carriageway's left edge; placement honoured where tagged.
double centre_offset(const Ctx& c, const std::vector<Slot>& lanes, const std::vector<double>& edge, int oneway,
                     std::string& used, const std::string& at = "") {
    // Untagged, the way lies in the middle of the lanes that carry traffic: mappers draw it along the
    // centre line, and parking strips, cycle lanes and shoulders widen the road outward from there
    // (seen on the real KITTI drive: Haid-und-Neu-Strasse, lanes=4 with parking:lane:left, whose way
    // lies on the painted centre line, 1.1 m from the middle of the whole width).
    double first = edge.back(), last = 0.0;
    for (std::size_t i = 0; i < lanes.size(); ++i)
        if (is_motor(lanes[i].lane.type)) first = std::min(first, edge[i]), last = std::max(last, edge[i + 1]);
    const double middle = last > first ? (first + last) / 2.0 : edge.back() / 2.0;
    struct Source {
        std::string key;
        Direction dir;
    };
    std::vector<Source> sources;
    const Direction traffic = oneway == -1 ? Direction::backward : Direction::forward;
    sources.push_back({"placement:forward" + at, Direction::forward});
    sources.push_back({"placement:backward" + at, Direction::backward});
    sources.push_back({"placement" + at, traffic});
    for (const auto& src : sources) {
        auto v = c.get(src.key);
        if (!v) continue;
        // The way moves between its neighbours' placements: the taper at the way split draws that.
        if (*v == "transition") return middle;
        const auto colon = v->find(':');
        const std::string_view where = v->substr(0, colon);
        const auto n = colon == std::string_view::npos ? std::nullopt : parse_count(v->substr(colon + 1));
        if ((where != "left_of" && where != "middle_of" && where != "right_of") || !n || *n < 1) {
            c.w.add("placement: malformed value", src.key + "=" + std::string(*v) + " (middle used)");
            return middle;
        }
        // Lanes of that direction (both-ways lanes count for either), in its own left-to-right order.
        std::vector<std::size_t> idx;
        for (std::size_t i = 0; i < lanes.size(); ++i) {
            const auto& l = lanes[i].lane;
            if (is_motor(l.type) && (l.direction == src.dir || l.direction == Direction::both)) idx.push_back(i);
        }
        if (src.dir == Direction::backward) std::reverse(idx.begin(), idx.end());
        if (static_cast<std::size_t>(*n) > idx.size()) {
            c.w.add("placement: no such lane", src.key + "=" + std::string(*v) + " (middle used)");
            return middle;
        }
        const std::size_t i = idx[*n - 1];
        const double left = edge[i], right = edge[i + 1];
        used = src.key + "=" + std::string(*v);
        if (where == "middle_of") return (left + right) / 2.0;
        // "left" is seen along the lane's direction; a backward lane's left is the frame's right.
        const bool frame_left = (where == "left_of") == (src.dir != Direction::backward);
        return frame_left ? left : right;
    }
    return middle;
}

/// Whether traffic in `d` may overtake across the centre line (overtaking*).
bool may_overtake(const Ctx& c, Direction d) {
    const std::string key = d == Direction::backward ? "overtaking:backward" : "overtaking:forward";
    auto v = c.get(key);
    if (!v) v = c.get("overtaking");
    return v && *v == "yes";
}

MarkingStyle combine(bool left_dashed, bool right_dashed) {
    if (left_dashed && right_dashed) return MarkingStyle::dashed;
    if (!left_dashed && !right_dashed) return MarkingStyle::solid;
    return left_dashed ? MarkingStyle::dashed_solid : MarkingStyle::solid_dashed;
}

/// Style of the line between lane a (left) and b (right).
MarkingStyle between(const Ctx& c, const Slot& a, const Slot& b) {
    const LaneType ta = a.lane.type, tb = b.lane.type;
    if (!is_motor(ta) || !is_motor(tb)) {
        const bool advisory = (ta == LaneType::bicycle && a.advisory) || (tb == LaneType::bicycle && b.advisory);
        return advisory ? MarkingStyle::dashed : MarkingStyle::solid;
    }
    const Direction da = a.lane.direction, db = b.lane.direction;
    if (da == Direction::both || db == Direction::both) {
        // A shared centre lane: dashed on its own side, solid on the through lane's side.
        if (da == db) return MarkingStyle::dashed;
        return combine(da == Direction::both, db == Direction::both);
    }
    if (da != db) return combine(may_overtake(c, da), may_overtake(c, db));
    // Same direction. Crossing from a means a moves to the frame's right.
    const bool bus_edge = ta != tb;
    auto crosses_right = [&](const Slot& s) {
        if (!s.change_tagged && bus_edge) return false;
        return s.lane.direction == Direction::forward ? s.can_right : s.can_left;
    };
    auto crosses_left = [&](const Slot& s) {
        if (!s.change_tagged && bus_edge) return false;
        return s.lane.direction == Direction::forward ? s.can_left : s.can_right;
    };
    return combine(crosses_right(a), crosses_left(b));
}

} // namespace

LaneLayout interpret_lanes(const Tags& tags, DrivingSide side, Warnings& warnings) {
    bool lanes_tagged = false;
    for (const auto& [k, v] : tags.items()) lanes_tagged = lanes_tagged || k == "lanes" || k.rfind("lanes:", 0) == 0;
    const auto road = road_highway(tags.get("highway").value_or(""), tags.get("construction").value_or(""), lanes_tagged);
    if (!road) return LaneLayout{}; // a footway, steps, a path, ...: no carriageway, no lanes, no lines
    const std::string highway(*road);
    const Ctx c{tags, side, warnings, highway_defaults(highway)};

    bool reversible = false;
    const int oneway = parse_oneway(c, reversible);
    bool contra_left = false, contra_right = false;
    const bool bus_left = busway_on(c, oneway, Side::left, contra_left);
    const bool bus_right = busway_on(c, oneway, Side::right, contra_right);

    const Counts n = motor_counts(c, oneway, bus_left ? 1 : 0, bus_right ? 1 : 0,
                                  (contra_left ? 1 : 0) + (contra_right ? 1 : 0));
    std::vector<Slot> motor = motor_lanes(n, side, c.def.lane_width);
    const auto listed_bicycle = insert_listed_bicycle_lanes(c, motor, oneway);
    designate_bus(c, motor, oneway, bus_left, bus_right);
    apply_change_lanes(c, motor, oneway);
    apply_turn_lanes(c, motor, oneway);
    bool lane_widths = false;
    apply_lane_widths(c, motor, oneway, lane_widths);
    if (reversible) {
        for (auto& s : motor) s.lane.direction = Direction::both;
    }

    // The whole cross-section, left to right.
    std::vector<Slot> lanes = side_lanes(c, oneway, Side::left, listed_bicycle);
    lanes.insert(lanes.end(), motor.begin(), motor.end());
    auto right = side_lanes(c, oneway, Side::right, listed_bicycle);
    lanes.insert(lanes.end(), right.rbegin(), right.rend());
    apply_carriageway_width(c, lanes, lane_widths);

    std::vector<double> edge{0.0};
    for (const auto& s : lanes) edge.push_back(edge.back() + s.lane.width);

    LaneLayout out;
    out.oneway = reversible ? 0 : oneway;
    out.forward = n.forward;
    out.backward = n.backward;
    out.both_ways = n.both;
    out.width = edge.back();
    out.centre_offset = centre_offset(c, lanes, edge, oneway, out.placement);
    // placement:start / placement:end: the OSM line moves across the carriageway along the way.
    out.centre_offset_start = out.centre_offset_end = out.centre_offset;
    for (const char* at : {":start", ":end"}) {
        bool tagged = false;
        for (const char* base : {"placement:forward", "placement:backward", "placement"}) {
            tagged = tagged || tags.get(std::string(base) + at).has_value();
        }
        if (!tagged) continue;
        std::string used;
        const double v = std::round(centre_offset(c, lanes, edge, oneway, used, at) * 1e4) / 1e4;
        (std::string(at) == ":start" ? out.centre_offset_start : out.centre_offset_end) = v;
        if (!used.empty()) out.placement += (out.placement.empty() ? "" : ";") + used;
    }

    // Living streets are shared spaces without paint unless tagged otherwise.
    const bool unmarked =
        tags.is("lane_markings", "no") || (highway == "living_street" && !tags.is("lane_markings", "yes"));
    for (const auto& s : lanes) out.lanes.push_back(s.lane);
    for (std::size_t k = 0; k <= lanes.size(); ++k) {
        MarkingLine line;
        // Tenth-of-a-millimetre rounding drops float noise like 8.9e-16 from sums of widths.
        line.offset = std::round((edge[k] - out.centre_offset) * 1e4) / 1e4;
        if (k == 0 || k == lanes.size()) {
            line.kind = MarkingKind::border;
            const auto& outer = lanes[k == 0 ? 0 : k - 1].lane;
            // Beside a motor lane the edge line is painted; beyond parking, a bicycle lane or a
            // shoulder lies the unpainted edge of the pavement.
            line.style = is_motor(outer.type) ? MarkingStyle::solid : MarkingStyle::none;
        } else {
            line.kind = MarkingKind::middle;
            line.style = between(c, lanes[k - 1], lanes[k]);
        }
        if (unmarked) line.style = MarkingStyle::none;
        out.markings.push_back(line);
    }
    return out;
}

} // namespace lanemap::gen
