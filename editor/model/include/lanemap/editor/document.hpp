#pragma once
// The editor's document model: a lane map's markings and junctions in a local metric frame, the
// selection, and every edit as a QUndoCommand (a drag of one node merges into one undo step). Depends
// on QtCore and QtGui only, so tests drive it without widgets. Reads and writes through the shared map
// library (lanemap::Store): saving is one transaction that also records each edit in the `edits`
// table; an autosave journal beside the map keeps unsaved work across a crash.
#include "lanemap/map/model.hpp"
#include "lanemap/map/projection.hpp"

#include <QObject>
#include <QPointF>
#include <QRectF>
#include <QSet>
#include <QString>
#include <QUndoStack>
#include <QVector>

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace lanemap::editor {

/// What a line across the road (a stop or give-way line, a crossing) carries beyond its points.
struct Across {
    TransverseKind kind = TransverseKind::stop_line;
    TransverseStyle style = TransverseStyle::solid;
    Direction direction = Direction::both;
    double depth = 0.5;             ///< metres along the road
    std::int64_t osm_node_id = 0;
    std::string source;
    bool operator==(const Across&) const = default;
};

/// One line as the editor holds it: a marking line, or (with `across`) paint across the road, edited
/// alike (move, nodes, split, delete; undo) and saved to its own table.
struct Line {
    std::int64_t id = 0;         ///< the map's row id; negative for lines made in this session
    std::int64_t road_id = 0, osm_way_id = 0;
    int position = 0;
    MarkingKind kind = MarkingKind::border;
    MarkingStyle style = MarkingStyle::solid;
    PaintColour colour = PaintColour::white; ///< the paint's colour and width, kept through edits
    double width = kDefaultLineWidth;
    QVector<QPointF> points;     ///< local metres (x east, y north)
    std::optional<Across> across; ///< set for a line across the road (kind and style then unused)
    bool operator==(const Line& o) const {
        return id == o.id && kind == o.kind && style == o.style && colour == o.colour && width == o.width && points == o.points &&
               across == o.across;
    }
};

/// The editor's key of a line across the road: negative, far below the ids of lines drawn in a session.
constexpr std::int64_t across_key(std::int64_t transverse_id) { return -(std::int64_t{1} << 40) - transverse_id; }
/// The transverse_markings row of a line across the road's key; 0 for one made in this session (a
/// piece split off), which has no row yet.
constexpr std::int64_t transverse_row(std::int64_t key) { return key < across_key(0) ? across_key(0) - key : 0; }

struct JunctionItem {
    std::int64_t id = 0;
    JunctionKind kind = JunctionKind::other;
    double complexity = 0;
    ReviewStatus status = ReviewStatus::unreviewed;
    QString reason; ///< why the generator flagged it needs_fix (empty for the others)
    std::vector<std::int64_t> osm_node_ids;
    QVector<QPointF> polygon; ///< local metres
    QPointF centre;
};

/// A stop line, give-way line or crossing as drawn (from its Line).
struct TransverseItem {
    std::int64_t id = 0; ///< the Line's key
    TransverseKind kind = TransverseKind::stop_line;
    TransverseStyle style = TransverseStyle::solid;
    double depth = 0.5;       ///< metres along the road
    QVector<QPointF> points;  ///< local metres, across the road
};

/// A turn arrow or lane symbol, as read (shown, not edited).
struct SymbolItem {
    std::int64_t id = 0;
    SymbolKind kind = SymbolKind::arrow;
    QString value;        ///< an arrow's turns ("left;through"), "BUS", "bicycle"
    double bearing = 0.0; ///< degrees clockwise from north the traffic drives
    double length = 5.0;  ///< metres along the lane
    QPointF at;           ///< local metres
};

class Document : public QObject {
    Q_OBJECT
public:
    /// Opens a map (throws lanemap::Error). The local frame's origin is the map's centre.
    explicit Document(const QString& path, QObject* parent = nullptr);
    ~Document() override;

    const QString& path() const { return path_; }
    const LocalProjection& projection() const { return *proj_; }
    const std::map<std::int64_t, Line>& lines() const { return lines_; }
    const Line* line(std::int64_t id) const;
    const std::vector<JunctionItem>& junctions() const { return junctions_; }
    /// The lines across the road, from the lines with `across`.
    std::vector<TransverseItem> transverse() const;
    const std::vector<SymbolItem>& symbols() const { return symbols_; }
    /// The OSM centrelines (local metres), read with the map; roads the editor or an import made for
    /// their lines (highway=manual, lanelet2) are left out.
    const std::vector<QVector<QPointF>>& roads() const { return roads_; }
    QRectF bounds() const;
    /// The credit the map's source asks for (its `attribution` meta: "© OpenStreetMap contributors"
    /// for a map generated from OSM); empty when the map names none.
    const QString& attribution() const { return attribution_; }
    QUndoStack& undo_stack() { return undo_; }
    bool dirty() const { return !undo_.isClean(); }

    // Edits, each one undo step.
    void move_node(std::int64_t line, int index, QPointF to); ///< consecutive moves of one node merge
    void move_line(std::int64_t line, QPointF delta);
    void insert_node(std::int64_t line, int after_index, QPointF at);
    void delete_node(std::int64_t line, int index);        ///< a line left with one point is deleted
    void delete_line(std::int64_t line);
    std::int64_t add_line(const QVector<QPointF>& points, MarkingKind kind, MarkingStyle style);
    std::int64_t split_line(std::int64_t line, int index); ///< returns the new second part
    void join_lines(std::int64_t first, std::int64_t second); ///< second's points appended to first
    void set_properties(std::int64_t line, MarkingKind kind, MarkingStyle style);
    void set_review(std::int64_t junction, ReviewStatus status);

    // Selection and snapping (tolerances in metres).
    QSet<std::int64_t> selection;
    std::optional<std::int64_t> line_at(QPointF p, double tolerance) const;
    std::optional<std::pair<std::int64_t, int>> node_at(QPointF p, double tolerance) const;
    void select_box(const QRectF& box);
    QPointF snap(QPointF p, double tolerance, std::int64_t exclude_line = 0) const;

    /// The junction review queue: needs_fix first, then unreviewed, by complexity (highest first).
    std::vector<const JunctionItem*> review_queue() const;

    /// Writes every change in one transaction, records them in `edits`, marks the stack clean and
    /// removes the journal. Throws lanemap::Error (the map is then unchanged).
    void save();
    /// Writes the map with every change to `target` (a copy of the saved map, the changes saved into
    /// it in one transaction, renamed into place when complete) and goes on editing that file; the map
    /// it was opened from stays as last saved, and its autosave journal goes (the work is in `target`
    /// now). The same file under any spelling is a plain save. Throws lanemap::Error (then neither
    /// file has changed, and the document still edits the old one).
    void save_as(const QString& target);

    /// The autosave journal: ".NAME.journal.json" beside the map.
    QString journal_path() const;
    /// A journal from an earlier session that did not save (a crash).
    bool recovery_available() const;
    /// Applies the journal as one undo step.
    void recover();
    /// Drops the journal without applying it.
    void discard_recovery();

    // Used by the commands.
    void apply_state(std::int64_t id, const std::optional<Line>& state);
    void apply_review(std::int64_t junction, ReviewStatus status);

signals:
    void changed();

private:
    void write_journal();
    std::int64_t next_new_id() { return next_new_--; }

    QString path_;
    QString attribution_;
    std::unique_ptr<LocalProjection> proj_;
    std::map<std::int64_t, Line> lines_;
    std::map<std::int64_t, Line> original_; ///< as loaded
    std::vector<JunctionItem> junctions_;
    std::vector<QVector<QPointF>> roads_;
    std::vector<SymbolItem> symbols_;
    std::map<std::int64_t, ReviewStatus> original_review_;
    QUndoStack undo_;
    std::int64_t next_new_ = -1;
};

} // namespace lanemap::editor
