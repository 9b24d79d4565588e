#include "main_window.hpp"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>
#include <QToolBar>
#include "lanemap/map/error.hpp"
#include <QCheckBox>
#include <QCloseEvent>
#include <QDockWidget>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QSlider>
#include <QStatusBar>
#include <QVBoxLayout>
#include <QWheelEvent>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <tuple>
#include <cmath>

namespace lanemap::editor {

MapWidget::MapWidget(Document& doc, QWidget* parent) : QWidget(parent), doc_(doc) {
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    const QRectF b = doc.bounds();
    view.centre = b.center();
    view.metres_per_px = std::max(b.width() / 1200.0, b.height() / 800.0);
    connect(&doc_, &Document::changed, this, [this] {
        cache_.invalidate();
        update();
    });
    // Once the view is still, render it afresh at full quality.
    settle_ = new QTimer(this);
    settle_->setSingleShot(true);
    settle_->setInterval(200);
    connect(settle_, &QTimer::timeout, this, [this] {
        cache_.invalidate();
        update();
    });
}

void MapWidget::zoom_to(QPointF c, double mpp) {
    view.centre = c, view.metres_per_px = mpp;
    cache_.invalidate();
    update();
    emit scale_changed(mpp);
}

void MapWidget::zoom_to_area(const QRectF& area) {
    const QSize s = size().isEmpty() ? QSize(1000, 700) : size();
    // A point or a line along an axis still gets a view of a few metres.
    const double w = std::max(area.width(), 5.0), h = std::max(area.height(), 5.0);
    zoom_to(area.center(), 1.1 * std::max(w / s.width(), h / s.height()));
}

void MapWidget::resizeEvent(QResizeEvent*) { view.size = size(); }

QPointF MapWidget::cursor_local() const { return view.to_local(mapFromGlobal(QCursor::pos())); }

void MapWidget::paintEvent(QPaintEvent*) {
    QPainter p(this);
    view.size = size();
    cache_.draw(p, doc_, view, layers, doc_.roads(), findings);
    draw_attribution(p, size(), doc_.attribution());
    draw_scale_bar(p, size(), view.metres_per_px);
    if (drawing_ && !drawn_.isEmpty()) {
        p.setPen(QPen(QColor(0, 200, 255), 2, Qt::DashLine));
        for (int i = 1; i < drawn_.size(); ++i) p.drawLine(view.to_screen(drawn_[i - 1]), view.to_screen(drawn_[i]));
        p.drawLine(view.to_screen(drawn_.back()), QPointF(last_));
    }
}

void MapWidget::mousePressEvent(QMouseEvent* e) {
    press_ = last_ = e->pos();
    const QPointF at = view.to_local(e->position());
    const double tol = 8 * view.metres_per_px;
    if (e->button() != Qt::LeftButton) {
        panning_ = true;
        return;
    }
    if (drawing_) {
        drawn_.push_back(doc_.snap(at, tol));
        update();
        return;
    }
    if (e->modifiers() & Qt::ShiftModifier) {
        boxing_ = true;
        return;
    }
    if (const auto n = doc_.node_at(at, tol); n && doc_.selection.contains(n->first)) {
        dragging_ = n, selected_node_ = n;
        return;
    }
    doc_.selection.clear();
    selected_node_.reset();
    if (const auto l = doc_.line_at(at, tol)) {
        doc_.selection.insert(*l);
        if (e->modifiers() & Qt::ControlModifier) moving_line_ = *l;
    }
    emit doc_.changed();
}

void MapWidget::mouseMoveEvent(QMouseEvent* e) {
    const QPoint d = e->pos() - last_;
    last_ = e->pos();
    emit cursor_moved(view.to_local(e->position()));
    if (panning_) {
        view.centre -= QPointF(d.x() * view.metres_per_px, -d.y() * view.metres_per_px);
        settle_->start();
        update();
    } else if (dragging_) {
        // Snap to other lines' nodes; every move of the drag merges into one undo step.
        doc_.move_node(dragging_->first, dragging_->second, doc_.snap(view.to_local(e->position()), 8 * view.metres_per_px, dragging_->first));
    } else if (moving_line_) {
        doc_.move_line(*moving_line_, QPointF(d.x() * view.metres_per_px, -d.y() * view.metres_per_px));
    } else if (drawing_ || boxing_) {
        update();
    }
}

void MapWidget::mouseReleaseEvent(QMouseEvent* e) {
    if (boxing_) doc_.select_box(QRectF(view.to_local(press_), view.to_local(e->position())).normalized());
    panning_ = boxing_ = false;
    dragging_.reset();
    moving_line_.reset();
}

void MapWidget::wheelEvent(QWheelEvent* e) {
    const QPointF before = view.to_local(e->position());
    view.metres_per_px *= std::pow(0.8, e->angleDelta().y() / 120.0);
    const QPointF after = view.to_local(e->position());
    view.centre += before - after;
    settle_->start();
    update();
    emit scale_changed(view.metres_per_px);
}

void MapWidget::start_drawing() {
    drawing_ = true, drawn_.clear();
    emit drawing_changed(true);
    update();
}

void MapWidget::stop_drawing() {
    const bool was = drawing_;
    drawing_ = false, drawn_.clear();
    if (was) emit drawing_changed(false);
    update();
}

void MapWidget::delete_selected() {
    if (selected_node_) doc_.delete_node(selected_node_->first, selected_node_->second), selected_node_.reset();
    else
        for (auto id : doc_.selection.values()) doc_.delete_line(id);
}

void MapWidget::insert_node_at_cursor() {
    if (doc_.selection.size() != 1) return;
    const QPointF cursor = cursor_local();
    const auto id = *doc_.selection.begin();
    const Line* l = doc_.line(id);
    int best = 0;
    double bd = 1e300;
    for (int i = 1; l && i < l->points.size(); ++i) {
        const QPointF m = (l->points[i - 1] + l->points[i]) / 2;
        if (const double dd = std::hypot(m.x() - cursor.x(), m.y() - cursor.y()); dd < bd) bd = dd, best = i - 1;
    }
    if (l) doc_.insert_node(id, best, cursor);
}

void MapWidget::split_at_selected_node() {
    if (selected_node_) doc_.split_line(selected_node_->first, selected_node_->second), selected_node_.reset();
}

void MapWidget::join_selected() {
    if (doc_.selection.size() == 2) doc_.join_lines(doc_.selection.values()[0], doc_.selection.values()[1]);
}

void MapWidget::keyPressEvent(QKeyEvent* e) {
    switch (e->key()) {
    case Qt::Key_Return:
    case Qt::Key_Enter:
        if (drawing_ && drawn_.size() >= 2) doc_.add_line(drawn_, MarkingKind::border, MarkingStyle::solid);
        stop_drawing();
        break;
    case Qt::Key_Escape:
        stop_drawing();
        doc_.selection.clear();
        selected_node_.reset();
        emit doc_.changed();
        break;
    default:
        QWidget::keyPressEvent(e);
    }
    update();
}

namespace {
/// Metres per pixel that fit the junction's area, with a margin, into a view of `size` (0.08 m per
/// pixel at least, the scale at which a small junction's lines are clear).
double fit_scale(const JunctionItem& j, QSize size) {
    if (j.polygon.isEmpty() || size.width() <= 0 || size.height() <= 0) return 0.08;
    double x0 = j.polygon[0].x(), x1 = x0, y0 = j.polygon[0].y(), y1 = y0;
    for (const auto& p : j.polygon) x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    // Centred on the centroid: the farther side decides.
    const double w = 2.0 * std::max(j.centre.x() - x0, x1 - j.centre.x()), h = 2.0 * std::max(j.centre.y() - y0, y1 - j.centre.y());
    return std::max(0.08, 1.25 * std::max(w / size.width(), h / size.height()));
}
} // namespace

void offer_recovery(Document& doc, QWidget* parent) {
    if (doc.recovery_available() &&
        QMessageBox::question(parent, "lanemap-editor", "The last session on " + doc.path() + " ended without saving. Recover its changes?") == QMessageBox::Yes)
        doc.recover();
}

MainWindow::MainWindow(std::unique_ptr<Document> doc, std::vector<std::unique_ptr<Imagery>> imagery, std::vector<Finding> findings)
    : doc_(std::move(doc)), imagery_(std::move(imagery)) {
    update_title();
    // The status bar from the start, so that the first message does not shrink the view; the cursor's
    // coordinates and the scale on its right.
    statusBar()->showMessage("ready");
    cursor_ = new QLabel;
    cursor_->setMinimumWidth(360);
    statusBar()->addPermanentWidget(cursor_);
    map_ = new MapWidget(*doc_, this);
    map_->findings = std::move(findings);
    for (const auto& im : imagery_) map_->layers.imagery.push_back(ImageryLayer::of(*im));
    setCentralWidget(map_);
    connect(map_, &MapWidget::cursor_moved, this, [this](QPointF p) { show_cursor(p); });
    connect(map_, &MapWidget::scale_changed, this, [this] { show_cursor(map_->view.to_local(map_->mapFromGlobal(QCursor::pos()))); });
    build_menus();
    layer_panel_ = new QWidget;
    new QVBoxLayout(layer_panel_);
    auto* ld = new QDockWidget("Layers", this);
    ld->setObjectName("layers");
    ld->setWidget(layer_panel_);
    addDockWidget(Qt::LeftDockWidgetArea, ld);
    build_layer_panel();
    // The review queue.
    queue_ = new QListWidget;
    connect(queue_, &QListWidget::currentRowChanged, this, [this](int row) {
        const auto q = doc_->review_queue();
        if (row < 0 || row >= static_cast<int>(q.size())) return;
        const JunctionItem& j = *q[static_cast<std::size_t>(row)];
        shown_junction_ = j.id;
        map_->zoom_to(j.centre, fit_scale(j, map_->size()));
    });
    auto* qd = new QDockWidget("Junction review", this);
    qd->setObjectName("review");
    queue_->setMinimumWidth(300);
    qd->setWidget(queue_);
    addDockWidget(Qt::RightDockWidgetArea, qd);
    // Properties of the selected line.
    auto* props = new QWidget;
    auto* pv = new QVBoxLayout(props);
    kind_ = new QComboBox, style_ = new QComboBox;
    for (auto k : {"middle", "border"}) kind_->addItem(k);
    for (auto s : {"solid", "dashed", "double_solid", "solid_dashed", "dashed_solid", "none"}) style_->addItem(s);
    pv->addWidget(new QLabel("marking"));
    pv->addWidget(kind_);
    pv->addWidget(new QLabel("style"));
    pv->addWidget(style_);
    pv->addStretch();
    auto apply = [this] {
        if (doc_->selection.size() != 1) return;
        const auto k = marking_kind_from(kind_->currentText().toStdString());
        const auto s = marking_style_from(style_->currentText().toStdString());
        if (k && s) doc_->set_properties(*doc_->selection.begin(), *k, *s);
    };
    connect(kind_, &QComboBox::activated, this, apply);
    connect(style_, &QComboBox::activated, this, apply);
    auto* pd = new QDockWidget("Properties", this);
    pd->setObjectName("properties");
    pd->setWidget(props);
    addDockWidget(Qt::RightDockWidgetArea, pd);
    connect(doc_.get(), &Document::changed, this, [this] { refresh_panels(); });
    refresh_panels();
    remember(doc_->path());
    resize(1400, 900);
}

void MainWindow::update_title() {
    // "[*]" is where Qt shows the unsaved-changes mark (setWindowModified).
    setWindowTitle(doc_->path() + "[*] — lanemap-editor");
}

void MainWindow::show_cursor(QPointF p) {
    const LonLat ll = doc_->projection().reverse({p.x(), p.y()});
    cursor_->setText(QString("%1° %2, %3° %4   1 px = %5 m")
                         .arg(std::abs(ll.lat), 0, 'f', 6)
                         .arg(ll.lat >= 0 ? "N" : "S")
                         .arg(std::abs(ll.lon), 0, 'f', 6)
                         .arg(ll.lon >= 0 ? "E" : "W")
                         .arg(map_->view.metres_per_px, 0, 'g', 3));
}

void MainWindow::build_menus() {
    auto* file = menuBar()->addMenu("&File");
    file->addAction("&Open…", QKeySequence::Open, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, "Open a lane map", QFileInfo(doc_->path()).absolutePath(), "lanemap maps (*.sqlite *.db);;All files (*)");
        if (!path.isEmpty()) open_map(path);
    });
    recent_ = file->addMenu("Open &Recent");
    connect(recent_, &QMenu::aboutToShow, this, [this] {
        recent_->clear();
        for (const QString& p : recent_maps()) recent_->addAction(p, this, [this, p] { open_map(p); });
        if (recent_->isEmpty()) recent_->addAction("(none)")->setEnabled(false);
    });
    file->addAction("Open &Imagery…", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_I), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, "Open imagery (any raster GDAL reads)", QFileInfo(doc_->path()).absolutePath(),
                                                          "Rasters (*.tif *.tiff *.jpg *.jpeg *.png *.jp2 *.vrt *.xml *.mbtiles *.gpkg *.img);;All files (*)");
        if (!path.isEmpty()) add_imagery(path);
    });
    file->addSeparator();
    file->addAction("&Save", QKeySequence::Save, this, [this] {
        try {
            doc_->save();
            statusBar()->showMessage("saved", 3000);
        } catch (const std::exception& e) {
            QMessageBox::critical(this, "lanemap-editor", QString("Could not save (the map is unchanged): ") + e.what());
        }
    });
    file->addAction("Save &As…", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, "Save the map as", QFileInfo(doc_->path()).absolutePath(), "lanemap maps (*.sqlite);;All files (*)");
        if (!path.isEmpty()) save_as(path);
    });
    file->addSeparator();
    file->addAction("&Quit", QKeySequence(Qt::CTRL | Qt::Key_Q), this, [this] { close(); });

    auto* edit = menuBar()->addMenu("&Edit");
    auto* undo = doc_->undo_stack().createUndoAction(this);
    undo->setShortcut(QKeySequence::Undo);
    auto* redo = doc_->undo_stack().createRedoAction(this);
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);

    // The tools, with JOSM's keys: S select, A draw, I insert a node, P split, C join, Delete.
    auto* tools = menuBar()->addMenu("&Tools");
    auto* bar = addToolBar("Tools");
    bar->setObjectName("tools");
    auto* modes = new QActionGroup(this);
    select_tool_ = modes->addAction("Select");
    draw_tool_ = modes->addAction("Draw line");
    select_tool_->setShortcut(QKeySequence(Qt::Key_S));
    draw_tool_->setShortcut(QKeySequence(Qt::Key_A));
    select_tool_->setToolTip("Select and move lines and nodes (S)");
    draw_tool_->setToolTip("Draw a line: click its points, Enter ends it (A)");
    for (auto* a : {select_tool_, draw_tool_}) a->setCheckable(true), tools->addAction(a), bar->addAction(a);
    select_tool_->setChecked(true);
    connect(select_tool_, &QAction::triggered, this, [this] { map_->stop_drawing(); });
    connect(draw_tool_, &QAction::triggered, this, [this] { map_->start_drawing(); });
    connect(map_, &MapWidget::drawing_changed, this, [this](bool on) { (on ? draw_tool_ : select_tool_)->setChecked(true); });
    tools->addSeparator();
    bar->addSeparator();
    struct Tool {
        const char* name;
        QKeySequence key;
        const char* tip;
        void (MapWidget::*act)();
    };
    for (const Tool& t : {Tool{"Insert node", QKeySequence(Qt::Key_I), "Insert a node into the selected line at the cursor (I)", &MapWidget::insert_node_at_cursor},
                          Tool{"Split", QKeySequence(Qt::Key_P), "Split the line at the selected node (P)", &MapWidget::split_at_selected_node},
                          Tool{"Join", QKeySequence(Qt::Key_C), "Join the two selected lines (C)", &MapWidget::join_selected},
                          Tool{"Delete", QKeySequence(Qt::Key_Delete), "Delete the selected node or lines (Delete)", &MapWidget::delete_selected}}) {
        auto* a = tools->addAction(t.name, map_, t.act);
        a->setShortcut(t.key);
        a->setToolTip(t.tip);
        if (t.act == &MapWidget::delete_selected) a->setShortcuts({QKeySequence(Qt::Key_Delete), QKeySequence(Qt::Key_Backspace)});
        bar->addAction(a);
    }

    // View, with JOSM's keys: 1 the whole map, 2 the imagery, 3 the selection.
    auto* view = menuBar()->addMenu("&View");
    bar->addSeparator();
    auto* all = view->addAction("Zoom to map", QKeySequence(Qt::Key_1), this, [this] { map_->zoom_to_area(doc_->bounds()); });
    auto* img = view->addAction("Zoom to imagery", QKeySequence(Qt::Key_2), this, [this] {
        QRectF area;
        for (const auto& im : map_->layers.imagery)
            if (im.layer.visible && im.source) area = area.isNull() ? im.source->bounds() : area.united(im.source->bounds());
        if (area.isNull()) return statusBar()->showMessage("no imagery shown", 3000);
        map_->zoom_to_area(area);
    });
    auto* sel = view->addAction("Zoom to selection", QKeySequence(Qt::Key_3), this, [this] {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const auto id : doc_->selection)
            if (const Line* l = doc_->line(id))
                for (const auto& p : l->points) x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
        if (x1 < x0) return statusBar()->showMessage("nothing selected", 3000);
        map_->zoom_to_area(QRectF(QPointF(x0, y0), QPointF(x1, y1)));
    });
    for (auto* a : {all, img, sel}) bar->addAction(a);

    auto* review = menuBar()->addMenu("&Review");
    review->addAction("Next junction", QKeySequence(Qt::Key_N), this, [this] { next_junction(1); });
    review->addAction("Previous junction", QKeySequence(Qt::SHIFT | Qt::Key_N), this, [this] { next_junction(-1); });
    for (auto [name, st, key] : {std::tuple{"Mark reviewed", ReviewStatus::reviewed, Qt::Key_R}, std::tuple{"Mark needs fix", ReviewStatus::needs_fix, Qt::Key_F}}) {
        // The mark is for the junction on screen, wherever the queue's order puts it afterwards.
        review->addAction(name, QKeySequence(Qt::CTRL | key), this, [this, st = st] {
            if (shown_junction_ != 0) doc_->set_review(shown_junction_, st);
        });
    }
}

void MainWindow::build_layer_panel() {
    auto* lv = static_cast<QVBoxLayout*>(layer_panel_->layout());
    while (QLayoutItem* item = lv->takeAt(0)) {
        delete item->widget();
        delete item;
    }
    auto add = [&](const QString& name, std::function<Layer&()> layer) {
        auto* box = new QCheckBox(name);
        box->setChecked(layer().visible);
        box->setToolTip(name);
        auto* op = new QSlider(Qt::Horizontal);
        op->setRange(0, 100);
        op->setValue(static_cast<int>(layer().opacity * 100));
        connect(box, &QCheckBox::toggled, this, [this, layer](bool on) { layer().visible = on, map_->refresh(); });
        connect(op, &QSlider::valueChanged, this, [this, layer](int v) { layer().opacity = v / 100.0, map_->refresh(); });
        lv->addWidget(box);
        lv->addWidget(op);
    };
    // Top of the list is top of the picture, as in QGIS: findings, junctions, markings, roads, then
    // the imagery, the one opened last first.
    if (!map_->findings.empty()) add("Drive findings", [this]() -> Layer& { return map_->layers.findings; });
    add("Junction areas", [this]() -> Layer& { return map_->layers.junctions; });
    add("Markings", [this]() -> Layer& { return map_->layers.markings; });
    add("Road centrelines", [this]() -> Layer& { return map_->layers.roads; });
    for (std::size_t i = map_->layers.imagery.size(); i-- > 0;)
        add("Imagery: " + map_->layers.imagery[i].name, [this, i]() -> Layer& { return map_->layers.imagery[i].layer; });
    lv->addStretch();
}

bool MainWindow::add_imagery(const QString& path) {
    try {
        imagery_.push_back(std::make_unique<Imagery>(path, doc_->projection()));
    } catch (const std::exception& e) {
        QMessageBox::critical(this, "lanemap-editor", e.what());
        return false;
    }
    map_->layers.imagery.push_back(ImageryLayer::of(*imagery_.back()));
    build_layer_panel();
    map_->refresh();
    statusBar()->showMessage("imagery: " + path, 3000);
    return true;
}

MainWindow* MainWindow::open_map(const QString& path) {
    std::error_code ec;
    if (std::filesystem::equivalent(path.toStdString(), doc_->path().toStdString(), ec)) return this;
    std::unique_ptr<Document> d;
    try {
        if (!QFileInfo::exists(path)) throw InputError("map '" + path.toStdString() + "' does not exist");
        d = std::make_unique<Document>(path);
    } catch (const std::exception& e) {
        QMessageBox::critical(this, "lanemap-editor", QString("Could not open the map: ") + e.what());
        return nullptr;
    }
    offer_recovery(*d, this);
    // The imagery comes along, reprojected to the new map's frame.
    std::vector<std::unique_ptr<Imagery>> images;
    for (const auto& im : imagery_) {
        try {
            images.push_back(std::make_unique<Imagery>(im->path(), d->projection()));
        } catch (const std::exception&) {
        }
    }
    auto* w = new MainWindow(std::move(d), std::move(images));
    w->setAttribute(Qt::WA_DeleteOnClose);
    w->show();
    close();
    return w;
}

bool MainWindow::save_as(const QString& path) {
    try {
        doc_->save_as(path);
    } catch (const std::exception& e) {
        QMessageBox::critical(this, "lanemap-editor", QString("Could not save as '") + path + "' (no file was changed): " + e.what());
        return false;
    }
    update_title();
    remember(doc_->path());
    statusBar()->showMessage("saved as " + path, 3000);
    return true;
}

QStringList MainWindow::recent_maps() {
    QSettings settings("lanemap", "lanemap-editor");
    QStringList kept;
    for (const QString& p : settings.value("recent_maps").toStringList())
        if (QFileInfo::exists(p)) kept.push_back(p);
    return kept;
}

void MainWindow::remember(const QString& path) {
    QSettings settings("lanemap", "lanemap-editor");
    QStringList list = recent_maps();
    const QString abs = QFileInfo(path).absoluteFilePath();
    list.removeAll(abs);
    list.prepend(abs);
    while (list.size() > 8) list.removeLast();
    settings.setValue("recent_maps", list);
}

void MainWindow::refresh_panels() {
    const QSignalBlocker b(queue_);
    queue_->clear();
    for (const auto* j : doc_->review_queue()) {
        const QString text = QString("%1  %2  complexity %3  (%4)")
                                 .arg(j->id)
                                 .arg(QString::fromStdString(std::string(to_string(j->kind))))
                                 .arg(j->complexity, 0, 'f', 1)
                                 .arg(QString::fromStdString(std::string(to_string(j->status))));
        // A junction flagged needs_fix says why, on a second line of its entry; the tooltip holds the
        // whole entry where the dock is narrow.
        const QString why = j->status == ReviewStatus::needs_fix && !j->reason.isEmpty() ? "\n    " + j->reason : QString();
        queue_->addItem(text + why);
        queue_->item(queue_->count() - 1)->setToolTip(text + (j->reason.isEmpty() ? QString() : "\n" + j->reason));
    }
    // The highlight stays on the junction on screen (a mark re-sorts the queue; the view stays).
    if (const int row = row_of_shown(); row >= 0) queue_->setCurrentRow(row);
    // The properties are those of the one selected line; with none (or several) there is nothing to show.
    // A line across the road has no lane-line kind or style (its own are shown in the status bar).
    const Line* one = doc_->selection.size() == 1 ? doc_->line(*doc_->selection.begin()) : nullptr;
    const Line* selected = one && !one->across ? one : nullptr;
    if (one && one->across)
        statusBar()->showMessage(QString("%1, %2, %3 m deep (%4)")
                                     .arg(QString::fromStdString(std::string(to_string(one->across->kind))))
                                     .arg(QString::fromStdString(std::string(to_string(one->across->style))))
                                     .arg(one->across->depth, 0, 'f', 2)
                                     .arg(QString::fromStdString(one->across->source)));
    kind_->setEnabled(selected != nullptr);
    style_->setEnabled(selected != nullptr);
    if (selected) {
        kind_->setCurrentText(QString::fromStdString(std::string(to_string(selected->kind))));
        style_->setCurrentText(QString::fromStdString(std::string(to_string(selected->style))));
    } else {
        kind_->setCurrentIndex(-1);
        style_->setCurrentIndex(-1);
    }
    setWindowModified(doc_->dirty());
}

int MainWindow::row_of_shown() const {
    const auto q = doc_->review_queue();
    for (std::size_t i = 0; i < q.size(); ++i)
        if (q[i]->id == shown_junction_) return static_cast<int>(i);
    return -1;
}

void MainWindow::next_junction(int step) {
    const int n = queue_->count();
    if (n == 0) return;
    const int row = row_of_shown();
    // Before the first junction is shown, N shows the head of the queue (Shift+N its tail).
    queue_->setCurrentRow(row < 0 ? (step > 0 ? 0 : n - 1) : ((row + step) % n + n) % n);
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!doc_->dirty()) return e->accept();
    const auto r = QMessageBox::question(this, "lanemap-editor", "Save the changes to the map?", QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (r == QMessageBox::Cancel) return e->ignore();
    if (r == QMessageBox::Save) {
        try {
            doc_->save();
        } catch (const std::exception& ex) {
            QMessageBox::critical(this, "lanemap-editor", QString("Could not save (the map is unchanged): ") + ex.what());
            return e->ignore();
        }
    } else {
        doc_->discard_recovery();
    }
    e->accept();
}

} // namespace lanemap::editor
