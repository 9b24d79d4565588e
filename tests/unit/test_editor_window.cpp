// The editor's window driven by synthetic mouse and key events (offscreen): select a line, drag one of
// its nodes (one undo step), undo with Ctrl+Z, delete with Delete, step the review queue with N.
#include "lanemap/generator/generate.hpp"
#include "main_window.hpp"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QStatusBar>
#include <QApplication>
#include <QListWidget>
#include <QTest>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace {

using namespace lanemap;
using namespace lanemap::editor;
namespace fs = std::filesystem;

TEST(EditorWindow, MouseAndKeys) {
    const auto dir = fs::temp_directory_path() / ("lanemap-window-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    gen::GenerateOptions o;
    o.input = std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm";
    o.output = (dir / "town.sqlite").string();
    gen::generate(o);
    auto doc = std::make_unique<Document>(QString::fromStdString(o.output));
    Document* d = doc.get();
    MainWindow win(std::move(doc), nullptr);
    win.show();
    win.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&win)); // menu shortcuts need the active window
    auto* map = win.findChild<MapWidget*>();
    ASSERT_TRUE(map);
    map->resize(1000, 700);
    // Zoom onto the first node of the longest line and click on the line near it.
    std::int64_t id = 0;
    int n = 0;
    for (const auto& [i, l] : d->lines())
        if (l.points.size() > n) n = static_cast<int>(l.points.size()), id = i;
    const QPointF node = d->line(id)->points[1];
    map->zoom_to(node, 0.05);
    map->view.size = map->size();
    const QPoint at = map->view.to_screen(node).toPoint();
    QTest::mouseClick(map, Qt::LeftButton, Qt::NoModifier, at);
    ASSERT_TRUE(d->selection.contains(id));
    // Drag the node 40 px right in several moves: one undo step.
    QTest::mousePress(map, Qt::LeftButton, Qt::NoModifier, at);
    for (int k = 1; k <= 8; ++k) {
        QMouseEvent move(QEvent::MouseMove, QPointF(at + QPoint(5 * k, 0)), map->mapToGlobal(QPointF(at + QPoint(5 * k, 0))), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(map, &move);
    }
    QTest::mouseRelease(map, Qt::LeftButton, Qt::NoModifier, at + QPoint(40, 0));
    EXPECT_EQ(d->undo_stack().count(), 1);
    EXPECT_NEAR(d->line(id)->points[1].x() - node.x(), 40 * 0.05, 0.06);
    QTest::keyClick(&win, Qt::Key_Z, Qt::ControlModifier);
    EXPECT_EQ(d->line(id)->points[1], node);
    // Select the line between two nodes (no node under the cursor), delete it, undo.
    QTest::keyClick(map, Qt::Key_Escape);
    const QPointF mid = (d->line(id)->points[1] + d->line(id)->points[2]) / 2;
    QTest::mouseClick(map, Qt::LeftButton, Qt::NoModifier, map->view.to_screen(mid).toPoint());
    ASSERT_TRUE(d->selection.contains(id));
    QTest::keyClick(map, Qt::Key_Delete);
    EXPECT_FALSE(d->line(id));
    d->undo_stack().undo();
    EXPECT_TRUE(d->line(id));
    // The review queue: N moves to a junction and zooms there.
    if (!d->junctions().empty()) {
        QTest::keyClick(&win, Qt::Key_N);
        // Zoomed so that the whole junction area is in view (0.08 m per pixel at least).
        EXPECT_GE(map->view.metres_per_px, 0.08 - 1e-9);
        const JunctionItem* shown = nullptr;
        for (const auto& j : d->junctions())
            if (j.id == win.shown_junction()) shown = &j;
        ASSERT_TRUE(shown);
        for (const auto& q : shown->polygon) {
            const QPointF s = map->view.to_screen(q);
            EXPECT_TRUE(QRectF(QPointF(0, 0), QSizeF(map->size())).contains(s)) << "junction corner off screen";
        }
    }
    // "Mark reviewed" acts on the junction on screen, twice over: the mark re-sorts the queue (reviewed
    // ones go last), and the list's highlight must stay on what the view shows, or the second mark
    // lands on a junction never shown.
    if (d->junctions().size() >= 3) {
        QAction* mark = nullptr;
        for (auto* a : win.findChildren<QAction*>())
            if (a->text() == "Mark reviewed") mark = a;
        ASSERT_TRUE(mark);
        auto* list = win.findChild<QListWidget*>();
        ASSERT_TRUE(list);
        auto status_of = [&](std::int64_t j) {
            for (const auto& item : d->junctions())
                if (item.id == j) return item.status;
            return ReviewStatus::unreviewed;
        };
        auto highlighted = [&] { return list->currentItem() ? list->currentItem()->text().section(' ', 0, 0).toLongLong() : 0; };
        const std::int64_t first = win.shown_junction();
        ASSERT_NE(first, 0);
        // A junction the generator flagged says why in its entry.
        for (int r = 0; r < list->count(); ++r)
            if (list->item(r)->text().contains("(needs_fix)")) EXPECT_TRUE(list->item(r)->text().contains("complexity") && list->item(r)->text().contains("\n    ")) << list->item(r)->text().toStdString();
        const QPointF view_before = map->view.centre;
        mark->trigger();
        EXPECT_EQ(status_of(first), ReviewStatus::reviewed);
        EXPECT_EQ(highlighted(), first) << "the list moved away from the junction on screen";
        EXPECT_EQ(map->view.centre, view_before);
        QTest::keyClick(&win, Qt::Key_N);
        const std::int64_t second = win.shown_junction();
        EXPECT_NE(second, first);
        EXPECT_EQ(highlighted(), second);
        mark->trigger();
        EXPECT_EQ(status_of(second), ReviewStatus::reviewed);
        int reviewed = 0;
        for (const auto& item : d->junctions()) reviewed += item.status == ReviewStatus::reviewed;
        EXPECT_EQ(reviewed, 2) << "a mark landed on a junction that was never shown";
    }
    // The window as a user sees it: the title carries Qt's unsaved-changes mark, the map source's
    // credit is on screen (not only in --screenshot output), the status bar is there before any save,
    // the properties are blank and disabled with nothing selected, and no imagery layer is listed
    // without imagery.
    EXPECT_TRUE(win.windowTitle().contains("[*]"));
    EXPECT_TRUE(win.isWindowModified());
    EXPECT_EQ(d->attribution(), QString::fromUtf8("© OpenStreetMap contributors"));
    const QImage shot = map->grab().toImage();
    const QColor corner = shot.pixelColor(shot.width() - 9, shot.height() - 12);
    EXPECT_GT(corner.lightness(), 200) << "no attribution box in the window's corner";
    EXPECT_TRUE(win.statusBar()->isVisible());
    QTest::keyClick(map, Qt::Key_Escape);
    d->selection.clear();
    emit d->changed();
    for (auto* box : win.findChildren<QComboBox*>()) {
        EXPECT_FALSE(box->isEnabled());
        EXPECT_EQ(box->currentIndex(), -1);
    }
    for (auto* box : win.findChildren<QCheckBox*>()) EXPECT_NE(box->text(), "Imagery");
    // A picture of the whole window, to look at: LANEMAP_WINDOW_SHOT=OUT.png.
    if (const char* out = std::getenv("LANEMAP_WINDOW_SHOT")) win.grab().save(QString::fromLocal8Bit(out));
    fs::remove_all(dir);
}

} // namespace

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
