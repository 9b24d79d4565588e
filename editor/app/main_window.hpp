#pragma once
// The editor's window: the map view, a layer panel, the junction review queue and a properties panel.
#include "renderer.hpp"

#include <QComboBox>
#include <QListWidget>
#include <QMainWindow>
#include <QTimer>
#include <QWidget>

#include <memory>

namespace lanemap::editor {

/// The map: left click selects (a node or a line; Shift adds, drag with Shift boxes), dragging a
/// selected node moves it (one undo step), Ctrl-drag moves the whole line, the right or middle button
/// pans, the wheel zooms. Keys in the spirit of JOSM: A draw a line (click points, Enter ends), Delete
/// deletes, I inserts a node at the cursor, P splits at the selected node, C joins two selected
/// lines, N / Shift+N next / previous junction to review.
class MapWidget : public QWidget {
    Q_OBJECT
public:
    MapWidget(Document& doc, Imagery* imagery, QWidget* parent = nullptr);
    ViewState view;
    Layers layers;
    std::vector<Finding> findings; ///< a drive's report (lanemap localize --report), drawn as a layer
    void zoom_to(QPointF centre, double metres_per_px);
    /// Layers or data changed: render afresh.
    void refresh() {
        cache_.invalidate();
        update();
    }

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent*) override;
    void mouseMoveEvent(QMouseEvent*) override;
    void mouseReleaseEvent(QMouseEvent*) override;
    void wheelEvent(QWheelEvent*) override;
    void keyPressEvent(QKeyEvent*) override;
    void resizeEvent(QResizeEvent*) override;

private:
    Document& doc_;
    Imagery* imagery_;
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
    MainWindow(std::unique_ptr<Document> doc, std::unique_ptr<Imagery> imagery, std::vector<Finding> findings = {});
    void next_junction(int step);
    std::int64_t shown_junction() const { return shown_junction_; }

protected:
    void closeEvent(QCloseEvent*) override;

private:
    void refresh_panels();
    std::unique_ptr<Document> doc_;
    std::unique_ptr<Imagery> imagery_;
    MapWidget* map_ = nullptr;
    QListWidget* queue_ = nullptr;
    QComboBox *kind_ = nullptr, *style_ = nullptr;
    /// The junction on screen (its id; 0 before the first): marks act on it, and the list's highlight
    /// follows it when marking re-sorts the queue.
    std::int64_t shown_junction_ = 0;
    int row_of_shown() const;
};

} // namespace lanemap::editor
