// The editor's window driven by synthetic mouse and key events (offscreen): select a line, drag one of
// its nodes (one undo step), undo with Ctrl+Z, delete with Delete, step the review queue with N; the
// menus and the toolbar (draw with A, zoom to map, imagery and selection), imagery layers from files
// with world files, the cursor's coordinates, Save As and Open with the recent files.
#include "lanemap/generator/generate.hpp"
#include "main_window.hpp"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QStatusBar>
#include <QApplication>
#include <QListWidget>
#include <QTest>
#include <QToolBar>
#include <QMenuBar>
#include <QImage>
#include <QTemporaryDir>
#include <QSettings>
#include "lanemap/map/error.hpp"
#include "lanemap/map/store.hpp"
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <QPointer>
#include <numbers>

namespace {

using namespace lanemap;
using namespace lanemap::editor;
namespace fs = std::filesystem;

/// A fresh folder `dir` with the sample town's map generated in it; returns the map's path.
std::string town_map_in(const fs::path& dir) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    gen::GenerateOptions o;
    o.input = std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm";
    o.output = (dir / "town.sqlite").string();
    gen::generate(o);
    return o.output;
}

TEST(EditorWindow, MouseAndKeys) {
    const auto dir = fs::temp_directory_path() / ("lanemap-window-" + std::to_string(::getpid()));
    auto doc = std::make_unique<Document>(QString::fromStdString(town_map_in(dir)));
    Document* d = doc.get();
    MainWindow win(std::move(doc));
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
        for (int r = 0; r < list->count(); ++r) {
            if (list->item(r)->text().contains("(needs_fix)")) {
                EXPECT_TRUE(list->item(r)->text().contains("complexity") && list->item(r)->text().contains("\n    ")) << list->item(r)->text().toStdString();
            }
        }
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


/// A grey PNG of `px` pixels a side with a world file covering `area` (local metres of `doc`'s frame)
/// in lon/lat degrees, or in web mercator metres with a .prj beside it, or without the .prj.
enum class Georef { degrees, mercator_prj, mercator_no_prj };
std::string write_world_file_image(const fs::path& dir, const std::string& name, const Document& doc, QRectF area, Georef g, int px = 64) {
    QImage img(px, px, QImage::Format_RGB32);
    img.fill(QColor(90, 90, 90));
    const std::string png = (dir / (name + ".png")).string();
    img.save(QString::fromStdString(png), "PNG");
    const LonLat a = doc.projection().reverse({area.left(), area.top()}), b = doc.projection().reverse({area.right(), area.bottom()});
    auto merc = [](LonLat p) {
        constexpr double R = 6378137.0, d = std::numbers::pi / 180;
        return std::pair{R * p.lon * d, R * std::log(std::tan(std::numbers::pi / 4 + p.lat * d / 2))};
    };
    double x0 = a.lon, y0 = std::max(a.lat, b.lat), x1 = b.lon, y1 = std::min(a.lat, b.lat);
    if (g != Georef::degrees) {
        const auto [mx0, my0] = merc({a.lon, std::max(a.lat, b.lat)});
        const auto [mx1, my1] = merc({b.lon, std::min(a.lat, b.lat)});
        x0 = mx0, y0 = my0, x1 = mx1, y1 = my1;
    }
    std::ofstream(dir / (name + ".pgw")) << std::setprecision(17) << (x1 - x0) / px << "\n0\n0\n" << (y1 - y0) / px << "\n" << x0 + (x1 - x0) / px / 2 << "\n" << y0 + (y1 - y0) / px / 2 << "\n";
    if (g == Georef::mercator_prj)
        std::ofstream(dir / (name + ".prj")) << R"(PROJCS["WGS_1984_Web_Mercator_Auxiliary_Sphere",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Mercator_Auxiliary_Sphere"],PARAMETER["False_Easting",0.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",0.0],PARAMETER["Standard_Parallel_1",0.0],PARAMETER["Auxiliary_Sphere_Type",0.0],UNIT["Meter",1.0]])";
    return png;
}

QAction* action_named(QWidget& w, const QString& text) {
    for (auto* a : w.findChildren<QAction*>())
        if (a->text() == text) return a;
    return nullptr;
}

bool shows(const MapWidget& map, const QRectF& area) {
    const QRectF screen(QPointF(-0.5, -0.5), QSizeF(map.size()) + QSizeF(1, 1));
    return screen.contains(map.view.to_screen(area.topLeft())) && screen.contains(map.view.to_screen(area.bottomRight()));
}

TEST(EditorWindow, MenusToolsImageryAndFiles) {
    const auto dir = fs::temp_directory_path() / ("lanemap-window-files-" + std::to_string(::getpid()));
    const std::string town = town_map_in(dir);
    auto doc = std::make_unique<Document>(QString::fromStdString(town));
    Document* d = doc.get();
    const QRectF whole = d->bounds();
    auto* win = new MainWindow(std::move(doc));
    win->show();
    win->activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(win));
    MapWidget* map = win->map();
    map->resize(1000, 700);
    map->view.size = map->size();
    // The menus a desktop map editor has, and a toolbar of the tools.
    QStringList menus;
    for (auto* a : win->menuBar()->actions()) menus << a->text();
    EXPECT_EQ(menus.join(","), "&File,&Edit,&Tools,&View,&Review");
    for (const char* name : {"&Open…", "Open &Recent", "Open &Imagery…", "&Save", "Save &As…", "&Quit", "Zoom to map", "Zoom to imagery", "Zoom to selection",
                             "Select", "Draw line", "Insert node", "Split", "Join", "Delete"})
        EXPECT_TRUE(action_named(*win, name)) << name;
    auto* bar = win->findChild<QToolBar*>();
    ASSERT_TRUE(bar);
    EXPECT_GE(bar->actions().size(), 9);

    // Imagery from files with world files: degrees as they are, metres through the .prj beside them;
    // metres without one is refused, naming what is missing.
    const QRectF west(whole.topLeft(), QSizeF(whole.width() / 2, whole.height()));
    const QRectF east(QPointF(whole.center().x(), whole.top()), QSizeF(whole.width() / 2, whole.height()));
    const std::string a = write_world_file_image(dir, "west", *d, west, Georef::degrees);
    const std::string b = write_world_file_image(dir, "east", *d, east, Georef::mercator_prj);
    const std::string c = write_world_file_image(dir, "bare", *d, east, Georef::mercator_no_prj);
    try {
        Imagery bare(QString::fromStdString(c), d->projection());
        ADD_FAILURE() << "a world file in metres without a .prj was taken";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(".prj"), std::string::npos) << e.what();
    }
    ASSERT_TRUE(win->add_imagery(QString::fromStdString(a)));
    ASSERT_TRUE(win->add_imagery(QString::fromStdString(b)));
    QStringList layers;
    for (auto* box : win->findChildren<QCheckBox*>()) layers << box->text();
    EXPECT_TRUE(layers.contains("Imagery: west.png") && layers.contains("Imagery: east.png")) << layers.join(",").toStdString();
    ASSERT_EQ(map->layers.imagery.size(), 2u);
    for (const auto& im : map->layers.imagery) {
        const QRectF want = im.name == "west.png" ? west : east;
        const QRectF got = im.source->bounds();
        EXPECT_NEAR(got.left(), want.left(), 0.5) << im.name.toStdString();
        EXPECT_NEAR(got.right(), want.right(), 0.5) << im.name.toStdString();
        EXPECT_NEAR(got.top(), want.top(), 0.5) << im.name.toStdString();
        EXPECT_NEAR(got.bottom(), want.bottom(), 0.5) << im.name.toStdString();
    }
    // The two layers drawn where they lie: grey in both halves of the map.
    map->zoom_to_area(whole);
    {
        const QImage shot = map->grab().toImage();
        for (const QRectF& half : {west, east}) {
            const QPointF at = map->view.to_screen(half.center() + QPointF(0, half.height() * 0.3));
            const QColor px = shot.pixelColor(at.toPoint());
            EXPECT_LT(std::abs(px.red() - 90), 40) << "no imagery drawn at " << at.x() << "," << at.y();
        }
    }

    // View: zoom to imagery, to map, to selection (key 3), each showing all of it.
    map->zoom_to(QPointF(0, 0), 0.01);
    action_named(*win, "Zoom to imagery")->trigger();
    EXPECT_TRUE(shows(*map, west.united(east)));
    EXPECT_LT(map->view.metres_per_px, 1.2 * std::max(whole.width() / 1000, whole.height() / 700) * 1.1);
    map->zoom_to(QPointF(0, 0), 0.01);
    QTest::keyClick(win, Qt::Key_1);
    EXPECT_TRUE(shows(*map, whole));
    const auto [id, line] = *d->lines().begin();
    d->selection = {id};
    QRectF box;
    for (const auto& p : line.points) box = box.isNull() ? QRectF(p, QSizeF(1e-9, 1e-9)) : box.united(QRectF(p, QSizeF(1e-9, 1e-9)));
    QTest::keyClick(win, Qt::Key_3);
    EXPECT_TRUE(shows(*map, box));
    EXPECT_LT(map->view.metres_per_px, std::max(whole.width() / 1000, whole.height() / 700));

    // The cursor's coordinates in the status bar, and a scale bar of a round length.
    QTest::mouseMove(map, QPoint(500, 350));
    QLabel* coords = nullptr;
    for (auto* l : win->statusBar()->findChildren<QLabel*>())
        if (l->text().contains("°")) coords = l;
    ASSERT_TRUE(coords);
    const LonLat centre = d->projection().reverse({map->view.to_local(QPointF(500, 350)).x(), map->view.to_local(QPointF(500, 350)).y()});
    EXPECT_TRUE(coords->text().contains(QString::number(centre.lat, 'f', 6))) << coords->text().toStdString();
    EXPECT_DOUBLE_EQ(scale_bar_metres(0.1), 10.0);
    EXPECT_DOUBLE_EQ(scale_bar_metres(1.0), 100.0);
    EXPECT_DOUBLE_EQ(scale_bar_metres(0.3), 20.0);
    EXPECT_DOUBLE_EQ(scale_bar_metres(0.013), 1.0);
    EXPECT_DOUBLE_EQ(scale_bar_metres(4.0), 500.0);

    // Draw a line with the tool (A), click three points, Enter: one new line, the select tool back.
    d->selection.clear();
    map->zoom_to(whole.center(), 0.2);
    const std::size_t before = d->lines().size();
    QTest::keyClick(win, Qt::Key_A);
    EXPECT_TRUE(map->drawing());
    EXPECT_TRUE(action_named(*win, "Draw line")->isChecked());
    for (const QPoint p : {QPoint(100, 100), QPoint(200, 120), QPoint(300, 160)}) QTest::mouseClick(map, Qt::LeftButton, Qt::NoModifier, p);
    QTest::keyClick(map, Qt::Key_Return);
    EXPECT_EQ(d->lines().size(), before + 1);
    EXPECT_FALSE(map->drawing());
    EXPECT_TRUE(action_named(*win, "Select")->isChecked());

    // Save As: a new file with the change, the old one untouched, the title and recent files follow.
    const std::string copy = (dir / "copy.sqlite").string();
    ASSERT_TRUE(win->save_as(QString::fromStdString(copy)));
    EXPECT_TRUE(win->windowTitle().startsWith(QString::fromStdString(copy)));
    EXPECT_FALSE(win->isWindowModified());
    EXPECT_EQ(Store::open(copy).query_int("SELECT count(*) FROM markings"), Store::open(town).query_int("SELECT count(*) FROM markings") + 1);
    EXPECT_EQ(MainWindow::recent_maps().value(0).toStdString(), fs::absolute(copy).string());
    EXPECT_EQ(MainWindow::recent_maps().value(1).toStdString(), fs::absolute(town).string());
    // Open the old map: a new window, with the imagery, and the old one goes.
    win->setAttribute(Qt::WA_DeleteOnClose);
    QPointer<MainWindow> old = win;
    MainWindow* next = win->open_map(QString::fromStdString(town));
    ASSERT_TRUE(next);
    ASSERT_NE(next, win);
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
    EXPECT_TRUE(old.isNull()) << "the old window stayed";
    EXPECT_EQ(next->document().path().toStdString(), town);
    EXPECT_EQ(next->document().lines().size(), before);
    EXPECT_EQ(next->map()->layers.imagery.size(), 2u);
    EXPECT_EQ(MainWindow::recent_maps().value(0).toStdString(), fs::absolute(town).string());
    delete next;
    fs::remove_all(dir);
}

} // namespace

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    // The recent files live in QSettings: a configuration folder of the test's own, not the user's.
    QTemporaryDir config;
    qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
    QApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
