#include "lanemap/editor/document.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/store.hpp"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QUndoCommand>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <filesystem>
#include <fstream>

namespace lanemap::editor {
namespace {

enum CommandId { kMoveNode = 1 };

// Every edit is a change of line states (and review statuses): before and after, so undo and redo
// are exact whatever the edit was.
class StateCommand : public QUndoCommand {
public:
    StateCommand(Document& doc, const QString& text) : QUndoCommand(text), doc_(doc) {}
    void change_line(std::int64_t id, std::optional<Line> before, std::optional<Line> after) {
        lines_.push_back({id, std::move(before), std::move(after)});
    }
    void change_review(std::int64_t id, ReviewStatus before, ReviewStatus after) { reviews_.push_back({id, before, after}); }
    void undo() override {
        for (auto it = lines_.rbegin(); it != lines_.rend(); ++it) doc_.apply_state(it->id, it->before);
        for (const auto& r : reviews_) doc_.apply_review(r.id, r.before);
    }
    void redo() override {
        for (const auto& l : lines_) doc_.apply_state(l.id, l.after);
        for (const auto& r : reviews_) doc_.apply_review(r.id, r.after);
    }
    int id() const override { return merge_id_; }
    bool mergeWith(const QUndoCommand* other) override {
        const auto* o = dynamic_cast<const StateCommand*>(other);
        if (!o || merge_id_ != kMoveNode || o->merge_key_ != merge_key_ || o->lines_.size() != 1 || lines_.size() != 1) return false;
        lines_[0].after = o->lines_[0].after; // a drag: first before, last after
        return true;
    }
    void set_merge(int id, std::pair<std::int64_t, int> key) { merge_id_ = id, merge_key_ = key; }
    /// After a save gave lines new row ids (old id -> new id, road id): the history then still undoes
    /// and redoes them, as in JOSM and QGIS.
    void renumber(const std::map<std::int64_t, std::pair<std::int64_t, std::int64_t>>& rows) {
        auto line = [&](Line& l) {
            const auto it = rows.find(l.id);
            if (it == rows.end()) return;
            l.id = it->second.first;
            if (l.road_id == 0) l.road_id = it->second.second;
        };
        for (auto& c : lines_) {
            if (const auto it = rows.find(c.id); it != rows.end()) c.id = it->second.first;
            if (c.before) line(*c.before);
            if (c.after) line(*c.after);
        }
        if (const auto it = rows.find(merge_key_.first); it != rows.end()) merge_key_.first = it->second.first;
    }

private:
    struct LineChange {
        std::int64_t id;
        std::optional<Line> before, after;
    };
    struct ReviewChange {
        std::int64_t id;
        ReviewStatus before, after;
    };
    Document& doc_;
    std::vector<LineChange> lines_;
    std::vector<ReviewChange> reviews_;
    int merge_id_ = -1;
    std::pair<std::int64_t, int> merge_key_{0, 0};
};

double seg_distance(QPointF p, QPointF a, QPointF b) {
    const QPointF d = b - a;
    const double l2 = QPointF::dotProduct(d, d);
    const double t = l2 > 0 ? std::clamp(QPointF::dotProduct(p - a, d) / l2, 0.0, 1.0) : 0.0;
    const QPointF q = a + t * d - p;
    return std::hypot(q.x(), q.y());
}

QJsonObject line_json(const Line& l, const LocalProjection& proj) {
    QJsonArray g;
    for (const auto& p : l.points) {
        const LonLat ll = proj.reverse({p.x(), p.y()});
        g.append(QJsonArray{ll.lon, ll.lat});
    }
    QJsonObject o{{"id", static_cast<qint64>(l.id)}, {"road_id", static_cast<qint64>(l.road_id)}, {"osm_way_id", static_cast<qint64>(l.osm_way_id)},
                  {"position", l.position}, {"marking", QString::fromStdString(std::string(to_string(l.kind)))},
                  {"style", QString::fromStdString(std::string(to_string(l.style)))}, {"geometry", g}};
    if (!l.across) o["colour"] = QString::fromStdString(std::string(to_string(l.colour))), o["width"] = l.width;
    if (l.across) {
        const Across& a = *l.across;
        o["across"] = QJsonObject{{"kind", QString::fromStdString(std::string(to_string(a.kind)))},
                                  {"style", QString::fromStdString(std::string(to_string(a.style)))},
                                  {"direction", QString::fromStdString(std::string(to_string(a.direction)))}, {"depth", a.depth},
                                  {"osm_node_id", static_cast<qint64>(a.osm_node_id)}, {"source", QString::fromStdString(a.source)}};
    }
    return o;
}

Line line_from_json(const QJsonObject& o, const LocalProjection& proj) {
    Line l;
    l.id = o["id"].toInteger(), l.road_id = o["road_id"].toInteger(), l.osm_way_id = o["osm_way_id"].toInteger();
    l.position = o["position"].toInt();
    l.kind = marking_kind_from(o["marking"].toString().toStdString()).value_or(MarkingKind::border);
    l.style = marking_style_from(o["style"].toString().toStdString()).value_or(MarkingStyle::solid);
    // Edits recorded before lines had paint colours and widths: a white line of the default width.
    l.colour = paint_colour_from(o["colour"].toString("white").toStdString()).value_or(PaintColour::white);
    l.width = o["width"].toDouble(kDefaultLineWidth);
    if (!(l.width > 0.0 && l.width <= 1.0)) l.width = kDefaultLineWidth;
    for (const auto& v : o["geometry"].toArray()) {
        const auto a = v.toArray();
        const auto p = proj.forward({a[0].toDouble(), a[1].toDouble()});
        l.points.push_back({p.x, p.y});
    }
    if (o.contains("across")) {
        const auto a = o["across"].toObject();
        Across x;
        x.kind = transverse_kind_from(a["kind"].toString().toStdString()).value_or(TransverseKind::stop_line);
        x.style = transverse_style_from(a["style"].toString().toStdString()).value_or(TransverseStyle::solid);
        x.direction = direction_from(a["direction"].toString().toStdString()).value_or(Direction::both);
        x.depth = a["depth"].toDouble(0.5);
        x.osm_node_id = a["osm_node_id"].toInteger();
        x.source = a["source"].toString().toStdString();
        l.across = x;
    }
    return l;
}

std::string compact(const QJsonObject& o) { return QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString(); }

} // namespace

Document::Document(const QString& path, QObject* parent) : QObject(parent), path_(path) {
    const Store store = Store::open(path.toStdString(), Store::Mode::read_only);
    const Box b = store.bounds();
    if (!b.valid()) throw InputError("map '" + path.toStdString() + "' is empty");
    if (const auto a = store.meta("attribution")) attribution_ = QString::fromStdString(*a);
    proj_ = std::make_unique<LocalProjection>(LonLat{0.5 * (b.min_lon + b.max_lon), 0.5 * (b.min_lat + b.max_lat)});
    store.for_each_marking([&](const Marking& m) {
        Line l;
        l.id = m.id, l.road_id = m.road_id, l.osm_way_id = m.osm_way_id, l.position = m.position, l.kind = m.kind, l.style = m.style;
        l.colour = m.colour, l.width = m.width;
        for (const auto& p : m.geometry) {
            const auto q = proj_->forward(p);
            l.points.push_back({q.x, q.y});
        }
        lines_[l.id] = l;
    });
    store.for_each_junction([&](const Junction& j) {
        JunctionItem it;
        it.id = j.id, it.kind = j.kind, it.complexity = j.complexity, it.status = j.review_status, it.osm_node_ids = j.osm_node_ids;
        it.reason = QString::fromStdString(j.review_reason);
        QPointF c(0, 0);
        for (const auto& p : j.polygon) {
            const auto q = proj_->forward(p);
            it.polygon.push_back({q.x, q.y});
            c += QPointF(q.x, q.y);
        }
        if (!it.polygon.isEmpty()) it.centre = c / it.polygon.size();
        original_review_[j.id] = j.review_status;
        junctions_.push_back(std::move(it));
    });
    store.for_each_transverse([&](const TransverseMarking& t) {
        Line l;
        l.id = across_key(t.id), l.road_id = t.road_id;
        l.across = Across{t.kind, t.style, t.direction, t.depth, t.osm_node_id, t.source};
        for (const auto& p : t.geometry) {
            const auto q = proj_->forward(p);
            l.points.push_back({q.x, q.y});
        }
        lines_[l.id] = l;
    });
    store.for_each_symbol([&](const SurfaceSymbol& y) {
        const auto q = proj_->forward(y.at);
        symbols_.push_back({y.id, y.kind, QString::fromStdString(y.value), y.bearing, y.length, QPointF(q.x, q.y)});
    });
    store.for_each_road([&](const Road& r) {
        if (r.highway == "manual" || r.highway == "lanelet2") return;
        QVector<QPointF> l;
        for (const auto& p : r.geometry) {
            const auto q = proj_->forward(p);
            l.push_back({q.x, q.y});
        }
        roads_.push_back(std::move(l));
    });
    original_ = lines_;
    connect(&undo_, &QUndoStack::indexChanged, this, [this] {
        write_journal();
        emit changed();
    });
}

Document::~Document() {
    // Destroying the stack clears it, which would look like a clean state and drop the journal: the
    // journal must outlive an unsaved session (that is what it is for).
    disconnect(&undo_, nullptr, this, nullptr);
}

std::vector<TransverseItem> Document::transverse() const {
    std::vector<TransverseItem> out;
    for (const auto& [id, l] : lines_)
        if (l.across) out.push_back({id, l.across->kind, l.across->style, l.across->depth, l.points});
    return out;
}

const Line* Document::line(std::int64_t id) const {
    const auto it = lines_.find(id);
    return it == lines_.end() ? nullptr : &it->second;
}

QRectF Document::bounds() const {
    QRectF r;
    for (const auto& [id, l] : lines_)
        for (const auto& p : l.points) r = r.isNull() ? QRectF(p, QSizeF(1e-6, 1e-6)) : r.united(QRectF(p, QSizeF(1e-6, 1e-6)));
    return r;
}

void Document::apply_state(std::int64_t id, const std::optional<Line>& state) {
    if (state) lines_[id] = *state;
    else lines_.erase(id), selection.remove(id);
}

void Document::apply_review(std::int64_t junction, ReviewStatus status) {
    for (auto& j : junctions_)
        if (j.id == junction) j.status = status;
}

void Document::move_node(std::int64_t id, int index, QPointF to) {
    const Line* l = line(id);
    if (!l || index < 0 || index >= l->points.size()) return;
    Line after = *l;
    after.points[index] = to;
    auto* c = new StateCommand(*this, tr("Move node"));
    c->change_line(id, *l, after);
    c->set_merge(kMoveNode, {id, index});
    undo_.push(c);
}

void Document::move_line(std::int64_t id, QPointF delta) {
    const Line* l = line(id);
    if (!l) return;
    Line after = *l;
    for (auto& p : after.points) p += delta;
    auto* c = new StateCommand(*this, tr("Move line"));
    c->change_line(id, *l, after);
    undo_.push(c);
}

void Document::insert_node(std::int64_t id, int after_index, QPointF at) {
    const Line* l = line(id);
    if (!l || after_index < 0 || after_index >= l->points.size()) return;
    Line after = *l;
    after.points.insert(after_index + 1, at);
    auto* c = new StateCommand(*this, tr("Insert node"));
    c->change_line(id, *l, after);
    undo_.push(c);
}

void Document::delete_node(std::int64_t id, int index) {
    const Line* l = line(id);
    if (!l || index < 0 || index >= l->points.size()) return;
    auto* c = new StateCommand(*this, tr("Delete node"));
    if (l->points.size() <= 2) {
        c->change_line(id, *l, std::nullopt);
    } else {
        Line after = *l;
        after.points.remove(index);
        c->change_line(id, *l, after);
    }
    undo_.push(c);
}

void Document::delete_line(std::int64_t id) {
    const Line* l = line(id);
    if (!l) return;
    auto* c = new StateCommand(*this, tr("Delete line"));
    c->change_line(id, *l, std::nullopt);
    undo_.push(c);
}

std::int64_t Document::add_line(const QVector<QPointF>& points, MarkingKind kind, MarkingStyle style) {
    if (points.size() < 2) return 0;
    Line l;
    l.id = next_new_id(), l.kind = kind, l.style = style, l.points = points;
    auto* c = new StateCommand(*this, tr("Draw line"));
    c->change_line(l.id, std::nullopt, l);
    undo_.push(c);
    return l.id;
}

std::int64_t Document::split_line(std::int64_t id, int index) {
    const Line* l = line(id);
    if (!l || index <= 0 || index >= l->points.size() - 1) return 0;
    Line first = *l, second = *l;
    first.points = l->points.mid(0, index + 1);
    second.points = l->points.mid(index);
    second.id = next_new_id();
    auto* c = new StateCommand(*this, tr("Split line"));
    c->change_line(id, *l, first);
    c->change_line(second.id, std::nullopt, second);
    undo_.push(c);
    return second.id;
}

void Document::join_lines(std::int64_t a, std::int64_t b) {
    const Line* la = line(a);
    const Line* lb = line(b);
    if (!la || !lb || a == b) return;
    if (la->across.has_value() != lb->across.has_value()) return; // a lane line and a stop line are not one line
    Line joined = *la;
    QVector<QPointF> tail = lb->points;
    // Join at the nearest ends.
    auto d = [](QPointF p, QPointF q) { return std::hypot(p.x() - q.x(), p.y() - q.y()); };
    if (d(la->points.front(), lb->points.front()) < d(la->points.back(), lb->points.front()) &&
        d(la->points.front(), lb->points.front()) < d(la->points.back(), lb->points.back()))
        std::reverse(joined.points.begin(), joined.points.end());
    if (d(joined.points.back(), tail.back()) < d(joined.points.back(), tail.front())) std::reverse(tail.begin(), tail.end());
    if (d(joined.points.back(), tail.front()) < 0.05) tail.removeFirst();
    joined.points += tail;
    auto* c = new StateCommand(*this, tr("Join lines"));
    c->change_line(a, *la, joined);
    c->change_line(b, *lb, std::nullopt);
    undo_.push(c);
}

void Document::set_properties(std::int64_t id, MarkingKind kind, MarkingStyle style) {
    const Line* l = line(id);
    if (!l || l->across || (l->kind == kind && l->style == style)) return;
    Line after = *l;
    after.kind = kind, after.style = style;
    auto* c = new StateCommand(*this, tr("Set properties"));
    c->change_line(id, *l, after);
    undo_.push(c);
}

void Document::set_review(std::int64_t junction, ReviewStatus status) {
    for (const auto& j : junctions_) {
        if (j.id != junction || j.status == status) continue;
        auto* c = new StateCommand(*this, tr("Review junction"));
        c->change_review(junction, j.status, status);
        undo_.push(c);
        return;
    }
}

std::optional<std::int64_t> Document::line_at(QPointF p, double tol) const {
    std::optional<std::int64_t> best;
    double bd = tol;
    for (const auto& [id, l] : lines_)
        for (int i = 1; i < l.points.size(); ++i)
            if (const double d = seg_distance(p, l.points[i - 1], l.points[i]); d <= bd) bd = d, best = id;
    return best;
}

std::optional<std::pair<std::int64_t, int>> Document::node_at(QPointF p, double tol) const {
    std::optional<std::pair<std::int64_t, int>> best;
    double bd = tol;
    for (const auto& [id, l] : lines_)
        for (int i = 0; i < l.points.size(); ++i)
            if (const double d = std::hypot(l.points[i].x() - p.x(), l.points[i].y() - p.y()); d <= bd) bd = d, best = std::pair{id, i};
    return best;
}

void Document::select_box(const QRectF& box) {
    selection.clear();
    for (const auto& [id, l] : lines_)
        if (std::all_of(l.points.begin(), l.points.end(), [&](QPointF p) { return box.contains(p); })) selection.insert(id);
    emit changed();
}

QPointF Document::snap(QPointF p, double tol, std::int64_t exclude) const {
    QPointF best = p;
    double bd = tol;
    for (const auto& [id, l] : lines_) {
        if (id == exclude) continue;
        for (const auto& q : l.points)
            if (const double d = std::hypot(q.x() - p.x(), q.y() - p.y()); d <= bd) bd = d, best = q;
    }
    return best;
}

std::vector<const JunctionItem*> Document::review_queue() const {
    std::vector<const JunctionItem*> q;
    for (const auto& j : junctions_) q.push_back(&j);
    auto rank = [](ReviewStatus s) { return s == ReviewStatus::needs_fix ? 0 : s == ReviewStatus::unreviewed ? 1 : 2; };
    std::stable_sort(q.begin(), q.end(), [&](const JunctionItem* a, const JunctionItem* b) {
        return rank(a->status) != rank(b->status) ? rank(a->status) < rank(b->status) : a->complexity > b->complexity;
    });
    return q;
}

void Document::save() {
    Store store = Store::open(path_.toStdString(), Store::Mode::read_write);
    const std::string now = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
    std::map<std::int64_t, std::pair<std::int64_t, std::int64_t>> new_rows; ///< old id -> new id, road id
    {
        Transaction tx(store);
        auto to_marking = [&](const Line& l) {
            Marking m;
            m.id = l.id, m.road_id = l.road_id, m.osm_way_id = l.osm_way_id, m.position = l.position, m.kind = l.kind, m.style = l.style;
            m.colour = l.colour, m.width = l.width;
            for (const auto& p : l.points) m.geometry.push_back(proj_->reverse({p.x(), p.y()}));
            return m;
        };
        auto to_transverse = [&](const Line& l) {
            const Across& a = *l.across;
            TransverseMarking t;
            t.id = transverse_row(l.id), t.road_id = l.road_id, t.osm_node_id = a.osm_node_id, t.kind = a.kind, t.style = a.style;
            t.direction = a.direction, t.depth = a.depth, t.source = a.source;
            for (const auto& p : l.points) t.geometry.push_back(proj_->reverse({p.x(), p.y()}));
            return t;
        };
        auto record = [&](const char* action, const Line& keyed, const std::optional<Line>& before, const std::optional<Line>& after, std::int64_t id) {
            Edit e;
            e.time = now, e.object = keyed.across ? "transverse" : "marking", e.object_id = id, e.action = action;
            e.osm_way_id = keyed.across ? 0 : keyed.osm_way_id, e.position = keyed.across ? -1 : keyed.position;
            if (before) e.before_json = compact(line_json(*before, *proj_));
            if (after) e.after_json = compact(line_json(*after, *proj_));
            store.insert_edit(e);
        };
        for (const auto& [id, orig] : original_) {
            const auto it = lines_.find(id);
            const std::int64_t row = orig.across ? transverse_row(id) : id;
            if (it == lines_.end()) {
                if (orig.across) store.delete_transverse(row);
                else store.delete_marking(id);
                record("delete", orig, orig, std::nullopt, row);
            } else if (!(it->second == orig)) {
                if (orig.across) store.update_transverse(to_transverse(it->second));
                else store.update_marking(to_marking(it->second));
                record("modify", orig, orig, it->second, row);
            }
        }
        for (auto& [id, l] : lines_) {
            // New: drawn or split off in this session, or brought back by an undo past a save that
            // deleted it.
            if (original_.count(id)) continue;
            if (l.across) {
                // A piece of a line across the road (a split): a row of its own on the same road.
                TransverseMarking t = to_transverse(l);
                store.insert_transverse(t);
                Line saved = l;
                saved.id = across_key(t.id);
                new_rows[id] = {saved.id, l.road_id};
                record("create", saved, std::nullopt, saved, t.id);
                continue;
            }
            // A drawn line gets a road row of its own (the schema links every marking to a road).
            Marking m = to_marking(l);
            Road road;
            road.highway = "manual";
            road.osm_way_id = l.osm_way_id;
            road.geometry = m.geometry;
            if (l.road_id == 0) store.insert_road(road), m.road_id = road.id;
            store.insert_marking(m);
            new_rows[id] = {m.id, m.road_id};
            Line saved = l;
            saved.id = m.id, saved.road_id = m.road_id;
            record("create", saved, std::nullopt, saved, m.id);
        }
        for (const auto& j : junctions_) {
            if (original_review_[j.id] == j.status) continue;
            store.set_review_status(j.id, j.status);
            Edit e;
            e.time = now, e.object = "junction", e.object_id = j.id, e.action = "review";
            QJsonArray nodes;
            for (auto n : j.osm_node_ids) nodes.append(static_cast<qint64>(n));
            e.before_json = compact({{"osm_node_ids", nodes}, {"review_status", QString::fromStdString(std::string(to_string(original_review_[j.id])))}});
            e.after_json = compact({{"osm_node_ids", nodes}, {"review_status", QString::fromStdString(std::string(to_string(j.status)))}});
            store.insert_edit(e);
        }
        // Moved, drawn, split or joined lines: their topology again, from the saved geometry.
        store.rebuild_successors();
        tx.commit();
    }
    // The saved state is the new original; new lines take their row ids, in the lines and in the undo
    // history alike, which survives the save (undo past it and save again, as in JOSM and QGIS).
    std::map<std::int64_t, Line> renumbered;
    for (auto& [id, l] : lines_) {
        Line c = l;
        if (const auto it = new_rows.find(id); it != new_rows.end()) c.id = it->second.first, c.road_id = it->second.second;
        renumbered[c.id] = c;
    }
    lines_ = renumbered;
    original_ = lines_;
    for (const auto& j : junctions_) original_review_[j.id] = j.status;
    if (!new_rows.empty()) {
        std::function<void(const QUndoCommand*)> walk = [&](const QUndoCommand* c) {
            // The stack hands out const commands; they are this document's own, renumbered in place.
            if (auto* sc = dynamic_cast<StateCommand*>(const_cast<QUndoCommand*>(c))) sc->renumber(new_rows);
            for (int k = 0; k < c->childCount(); ++k) walk(c->child(k));
        };
        for (int i = 0; i < undo_.count(); ++i) walk(undo_.command(i));
        QSet<std::int64_t> sel;
        for (const auto id : selection) sel.insert(new_rows.count(id) ? new_rows.at(id).first : id);
        selection = sel;
    }
    undo_.setClean();
    QFile::remove(journal_path());
    emit changed();
}

void Document::save_as(const QString& target) {
    namespace fs = std::filesystem;
    const std::string to = target.toStdString();
    std::error_code ec;
    if (fs::exists(to, ec) && fs::equivalent(to, path_.toStdString(), ec)) return save();
    AtomicFile out(to);
    Store::open(path_.toStdString()).copy_to(out.temp_path());
    const QString from = path_, from_journal = journal_path();
    // Should the rename fail after the save into the copy, the old map lacks the changes: they are
    // unsaved again (against what the old map holds).
    const auto lines_before = original_;
    const auto reviews_before = original_review_;
    path_ = QString::fromStdString(out.temp_path());
    try {
        save();
        out.commit();
    } catch (...) {
        path_ = from;
        if (undo_.isClean()) original_ = lines_before, original_review_ = reviews_before, undo_.resetClean(), write_journal();
        throw;
    }
    path_ = target;
    QFile::remove(from_journal);
    emit changed();
}

QString Document::journal_path() const {
    const QFileInfo fi(path_);
    return fi.dir().filePath("." + fi.fileName() + ".journal.json");
}

void Document::write_journal() {
    if (undo_.isClean()) {
        QFile::remove(journal_path());
        return;
    }
    // Everything that differs from the saved map: changed or new lines, deleted ids, reviews.
    QJsonArray changed, deleted, reviews;
    for (const auto& [id, l] : lines_) {
        const auto it = original_.find(id);
        if (it == original_.end() || !(it->second == l)) changed.append(line_json(l, *proj_));
    }
    for (const auto& [id, l] : original_)
        if (!lines_.count(id)) deleted.append(static_cast<qint64>(id));
    for (const auto& j : junctions_)
        if (original_review_[j.id] != j.status)
            reviews.append(QJsonObject{{"id", static_cast<qint64>(j.id)}, {"review_status", QString::fromStdString(std::string(to_string(j.status)))}});
    const QJsonObject o{{"map", QFileInfo(path_).fileName()}, {"changed", changed}, {"deleted", deleted}, {"reviews", reviews}};
    const QByteArray bytes = QJsonDocument(o).toJson();
    AtomicFile out(journal_path().toStdString());
    {
        std::ofstream f(out.temp_path(), std::ios::binary);
        f.write(bytes.constData(), bytes.size());
        if (!f) return; // a journal that cannot be written must not stop editing
    }
    out.commit();
}

bool Document::recovery_available() const { return QFile::exists(journal_path()) && undo_.isClean(); }

void Document::discard_recovery() { QFile::remove(journal_path()); }

void Document::recover() {
    QFile f(journal_path());
    if (!f.open(QIODevice::ReadOnly)) return;
    const auto o = QJsonDocument::fromJson(f.readAll()).object();
    auto* c = new StateCommand(*this, tr("Recover unsaved work"));
    for (const auto& v : o["changed"].toArray()) {
        Line l = line_from_json(v.toObject(), *proj_);
        const Line* cur = line(l.id);
        c->change_line(l.id, cur ? std::optional<Line>(*cur) : std::nullopt, l);
        if (l.id <= next_new_) next_new_ = l.id - 1;
    }
    for (const auto& v : o["deleted"].toArray()) {
        const Line* cur = line(v.toInteger());
        if (cur) c->change_line(cur->id, *cur, std::nullopt);
    }
    for (const auto& v : o["reviews"].toArray()) {
        const auto r = v.toObject();
        const auto st = review_status_from(r["review_status"].toString().toStdString());
        for (const auto& j : junctions_)
            if (st && j.id == r["id"].toInteger()) c->change_review(j.id, j.status, *st);
    }
    undo_.push(c);
}

} // namespace lanemap::editor
