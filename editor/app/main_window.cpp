#include "main_window.hpp"

#include <QAction>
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
#include <cmath>

namespace lanemap::editor {

MapWidget::MapWidget(Document& doc, Imagery* imagery, QWidget* parent) : QWidget(parent), doc_(doc), imagery_(imagery) {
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
}

void MapWidget::resizeEvent(QResizeEvent*) { view.size = size(); }

void MapWidget::paintEvent(QPaintEvent*) {
    QPainter p(this);
    view.size = size();
    cache_.draw(p, doc_, imagery_, view, layers, doc_.roads(), findings);
    draw_attribution(p, size(), doc_.attribution());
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
}

void MapWidget::keyPressEvent(QKeyEvent* e) {
    const QPointF cursor = view.to_local(mapFromGlobal(QCursor::pos()));
    switch (e->key()) {
    case Qt::Key_A:
        drawing_ = true, drawn_.clear();
        break;
    case Qt::Key_Return:
    case Qt::Key_Enter:
        if (drawing_ && drawn_.size() >= 2) doc_.add_line(drawn_, MarkingKind::border, MarkingStyle::solid);
        drawing_ = false, drawn_.clear();
        break;
    case Qt::Key_Escape:
        drawing_ = false, drawn_.clear(), doc_.selection.clear();
        emit doc_.changed();
        break;
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
        if (selected_node_) doc_.delete_node(selected_node_->first, selected_node_->second), selected_node_.reset();
        else
            for (auto id : doc_.selection.values()) doc_.delete_line(id);
        break;
    case Qt::Key_I:
        if (doc_.selection.size() == 1) {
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
        break;
    case Qt::Key_P:
        if (selected_node_) doc_.split_line(selected_node_->first, selected_node_->second);
        break;
    case Qt::Key_C:
        if (doc_.selection.size() == 2) doc_.join_lines(doc_.selection.values()[0], doc_.selection.values()[1]);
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

MainWindow::MainWindow(std::unique_ptr<Document> doc, std::unique_ptr<Imagery> imagery, std::vector<Finding> findings)
    : doc_(std::move(doc)), imagery_(std::move(imagery)) {
    // "[*]" is where Qt shows the unsaved-changes mark (setWindowModified).
    setWindowTitle(doc_->path() + "[*] — lanemap-editor");
    // The status bar from the start, so that the first message does not shrink the view.
    statusBar()->showMessage("ready");
    map_ = new MapWidget(*doc_, imagery_.get(), this);
    map_->findings = std::move(findings);
    setCentralWidget(map_);
    auto* file = menuBar()->addMenu("&File");
    auto* save = file->addAction("&Save", this, [this] {
        try {
            doc_->save();
            statusBar()->showMessage("saved", 3000);
        } catch (const std::exception& e) {
            QMessageBox::critical(this, "lanemap-editor", QString("Could not save (the map is unchanged): ") + e.what());
        }
    });
    save->setShortcut(QKeySequence::Save);
    auto* edit = menuBar()->addMenu("&Edit");
    auto* undo = doc_->undo_stack().createUndoAction(this);
    undo->setShortcut(QKeySequence::Undo);
    auto* redo = doc_->undo_stack().createRedoAction(this);
    redo->setShortcut(QKeySequence::Redo);
    edit->addAction(undo);
    edit->addAction(redo);
    auto* review = menuBar()->addMenu("&Review");
    review->addAction("Next junction", QKeySequence(Qt::Key_N), this, [this] { next_junction(1); });
    review->addAction("Previous junction", QKeySequence(Qt::SHIFT | Qt::Key_N), this, [this] { next_junction(-1); });
    for (auto [name, st] : {std::pair{"Mark reviewed", ReviewStatus::reviewed}, std::pair{"Mark needs fix", ReviewStatus::needs_fix}}) {
        // The mark is for the junction on screen, wherever the queue's order puts it afterwards.
        review->addAction(name, this, [this, st = st] {
            if (shown_junction_ != 0) doc_->set_review(shown_junction_, st);
        });
    }
    // Layers: visibility and opacity.
    auto* layers = new QWidget;
    auto* lv = new QVBoxLayout(layers);
    for (auto [name, layer] : {std::pair{"Imagery", &map_->layers.imagery}, std::pair{"OSM roads", &map_->layers.roads},
                               std::pair{"Markings", &map_->layers.markings}, std::pair{"Junction areas", &map_->layers.junctions},
                               std::pair{"Drive findings", &map_->layers.findings}}) {
        if (layer == &map_->layers.imagery && !imagery_) continue; // no imagery opened: no such layer
        if (layer == &map_->layers.findings && map_->findings.empty()) continue; // no report opened
        auto* box = new QCheckBox(name);
        box->setChecked(layer->visible);
        auto* op = new QSlider(Qt::Horizontal);
        op->setRange(0, 100);
        op->setValue(static_cast<int>(layer->opacity * 100));
        connect(box, &QCheckBox::toggled, this, [this, layer = layer](bool on) { layer->visible = on, map_->refresh(); });
        connect(op, &QSlider::valueChanged, this, [this, layer = layer](int v) { layer->opacity = v / 100.0, map_->refresh(); });
        lv->addWidget(box);
        lv->addWidget(op);
    }
    lv->addStretch();
    auto* ld = new QDockWidget("Layers", this);
    ld->setWidget(layers);
    addDockWidget(Qt::LeftDockWidgetArea, ld);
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
    pd->setWidget(props);
    addDockWidget(Qt::RightDockWidgetArea, pd);
    connect(doc_.get(), &Document::changed, this, [this] { refresh_panels(); });
    refresh_panels();
    resize(1400, 900);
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
    const Line* selected = doc_->selection.size() == 1 ? doc_->line(*doc_->selection.begin()) : nullptr;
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
    if (r == QMessageBox::Save) doc_->save();
    else doc_->discard_recovery();
    e->accept();
}

} // namespace lanemap::editor
