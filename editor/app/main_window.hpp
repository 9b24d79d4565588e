#pragma once
// The editor's window: the map view, a layer panel, the junction review queue and a properties panel;
// the File, Edit, View, Tools and Review menus and a toolbar of the tools.
#include "renderer.hpp"

#include <QActionGroup>
#include <QComboBox>
#include <QLabel>
#include <QListWidget>
#include <QMainWindow>
#include <QTimer>
#include <QWidget>

#include <memory>

class QMenu;
class QVBoxLayout;

namespace lanemap::editor {

/// The map: left click selects (a node or a line; Shift adds, drag with Shift boxes), dragging a
/// selected node moves it (one undo step), Ctrl-drag moves the whole line, the right or middle button
/// pans, the wheel zooms. The tools (draw, insert, split, join, delete) are the window's actions, with
/// JOSM's keys; Enter ends a drawn line, Escape drops it and the selection.
class MapWidget : public QWidget {
    Q_OBJECT
public:
    explicit MapWidget(Document& doc, QWidget* parent = nullptr);
    ViewState view;
    Layers layers;
    std::vector<Finding> findings; ///< a drive's report (lanemap localize --report), drawn as a layer
    void zoom_to(QPointF centre, double metres_per_px);
    /// Shows all of `area` (local metres) with a small margin; an empty area is ignored.
    void zoom_to_area(const QRectF& area);
    /// Layers or data changed: render afresh.
    void refresh() {
        cache_.invalidate();
        update();
    }

    // The tools.
    bool drawing() const { return drawing_; }
    void start_drawing();
    void stop_drawing(); ///< drops a line being drawn
    void delete_selected();
    void insert_node_at_cursor();
    void split_at_selected_node();
    void join_selected();

signals:
    /// The cursor's place in local metres, as it moves over the map.
    void cursor_moved(QPointF local);
    /// A line is being drawn (true) or not.
    void drawing_changed(bool drawing);
    /// The scale changed (metres per pixel).
    void scale_changed(double metres_per_px);

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent*) override;
    void mouseMoveEvent(QMouseEvent*) override;
    void mouseReleaseEvent(QMouseEvent*) override;
    void wheelEvent(QWheelEvent*) override;
    void keyPressEvent(QKeyEvent*) override;
    void resizeEvent(QResizeEvent*) override;

private:
    QPointF cursor_local() const;
    Document& doc_;
    SceneCache cache_;
    QTimer* settle_ = nullptr;
    QPoint press_, last_;
    std::optional<std::pair<std::int64_t, int>> dragging_;
    std::optional<std::int64_t> moving_line_;
    bool panning_ = false, boxing_ = false, drawing_ = false;
    QVector<QPointF> drawn_;
    std::optional<std::pair<std::int64_t, int>> selected_node_;
};

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    MainWindow(std::unique_ptr<Document> doc, std::vector<std::unique_ptr<Imagery>> imagery = {}, std::vector<Finding> findings = {});
    void next_junction(int step);
    std::int64_t shown_junction() const { return shown_junction_; }
    Document& document() { return *doc_; }
    MapWidget* map() { return map_; }

    /// Adds a raster as an imagery layer on top of the others; false (and a message box) when GDAL
    /// cannot use it.
    bool add_imagery(const QString& path);
    /// Opens another map in a new window with this one's imagery, then closes this one (which asks
    /// to save its changes; cancelled, both stay open). Returns the new window, or null when the map
    /// could not be opened (a message box says why).
    MainWindow* open_map(const QString& path);
    /// Saves under a new name (Document::save_as) and goes on editing that file; false and a message
    /// box when it failed (nothing changed on disk then).
    bool save_as(const QString& path);
    /// Maps opened or saved lately, newest first (QSettings "lanemap/lanemap-editor", recent_maps).
    static QStringList recent_maps();

protected:
    void closeEvent(QCloseEvent*) override;

private:
    void build_menus();
    void build_layer_panel();
    void refresh_panels();
    void update_title();
    void remember(const QString& path);
    void show_cursor(QPointF local);
    std::unique_ptr<Document> doc_;
    std::vector<std::unique_ptr<Imagery>> imagery_;
    MapWidget* map_ = nullptr;
    QListWidget* queue_ = nullptr;
    QComboBox *kind_ = nullptr, *style_ = nullptr;
    QWidget* layer_panel_ = nullptr;
    QLabel* cursor_ = nullptr;
    QMenu* recent_ = nullptr;
    QAction *select_tool_ = nullptr, *draw_tool_ = nullptr;
    /// The junction on screen (its id; 0 before the first): marks act on it, and the list's highlight
    /// follows it when marking re-sorts the queue.
    std::int64_t shown_junction_ = 0;
    int row_of_shown() const;
};

/// Asks whether to recover an unsaved session's journal (when there is one) and applies it if so.
void offer_recovery(Document& doc, QWidget* parent);

} // namespace lanemap::editor
