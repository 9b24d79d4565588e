// bench/editor: the editor's frame time for pan and zoom with 100,000 markings in view (goal <= 16 ms)
// and the load time of a real map, against drawing the same lines as one plain QPainterPath each
// (the simplest thing a Qt program would do) in the same run.
#include "lanemap/editor/document.hpp"
#include "lanemap/map/store.hpp"
#include "renderer.hpp"

#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

using namespace lanemap;
using namespace lanemap::editor;

namespace {
double now_ms() { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    const std::string dir = std::filesystem::temp_directory_path() / ("lanemap-bench-editor-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    // 100,000 markings of 20 m in a 2 x 2 km square.
    const std::string path = dir + "/many.sqlite";
    {
        Store s = Store::create(path);
        s.set_bulk_mode();
        Transaction tx(s);
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u(0, 1);
        const LocalProjection proj(LonLat{9.5, 47.1});
        for (int i = 0; i < 100000; ++i) {
            const double x = 2000 * u(rng) - 1000, y = 2000 * u(rng) - 1000, a = 6.283 * u(rng);
            Road r;
            r.highway = "bench";
            r.geometry = {proj.reverse({x, y}), proj.reverse({x + 20 * std::cos(a), y + 20 * std::sin(a)})};
            s.insert_road(r);
            Marking m;
            m.road_id = r.id, m.style = i % 3 == 0 ? MarkingStyle::dashed : MarkingStyle::solid, m.kind = i % 2 ? MarkingKind::middle : MarkingKind::border;
            m.geometry = r.geometry;
            s.insert_marking(m);
        }
        tx.commit();
    }
    double t0 = now_ms();
    Document doc(QString::fromStdString(path));
    const double load_many = now_ms() - t0;
    ViewState v;
    v.size = QSize(1920, 1080);
    v.centre = doc.bounds().center();
    v.metres_per_px = 2000.0 / 1000;
    QImage img(v.size, QImage::Format_ARGB32_Premultiplied);
    Layers layers;
    layers.roads.visible = false;
    std::vector<double> frames, plain;
    for (int i = 0; i < 10; ++i) {
        // Pan and zoom a little each frame.
        v.centre += QPointF(5, 3);
        v.metres_per_px *= i % 2 ? 1.02 : 0.98;
        t0 = now_ms();
        QPainter p(&img);
        render(p, doc, v, layers, {});
        p.end();
        frames.push_back(now_ms() - t0);
        t0 = now_ms();
        QPainter q(&img);
        q.setRenderHint(QPainter::Antialiasing);
        q.setPen(QPen(Qt::white, 2));
        for (const auto& [id, l] : doc.lines()) {
            QPainterPath line;
            line.moveTo(v.to_screen(l.points[0]));
            for (int k = 1; k < l.points.size(); ++k) line.lineTo(v.to_screen(l.points[k]));
            q.drawPath(line);
        }
        q.end();
        plain.push_back(now_ms() - t0);
    }
    std::sort(frames.begin(), frames.end());
    std::sort(plain.begin(), plain.end());
    // The window's way: a scene cache reused while panning and zooming, 100 frames of a pan with a
    // zoom drift, re-rendering whenever the cache no longer covers the view.
    SceneCache cache;
    std::vector<double> cached;
    int renders = 0;
    for (int i = 0; i < 100; ++i) {
        v.centre += QPointF(8, 5);
        v.metres_per_px *= (i / 10) % 2 ? 1.01 : 0.99;
        t0 = now_ms();
        QPainter p(&img);
        renders += cache.draw(p, doc, v, layers, {});
        p.end();
        cached.push_back(now_ms() - t0);
    }
    std::sort(cached.begin(), cached.end());
    std::printf("100,000 markings in view (1920x1080), a full render: %.1f ms (median of 10); a QPainterPath per line: %.1f ms; load %.0f ms\n",
                frames[5], plain[5], load_many);
    std::printf("pan and zoom through the scene cache: median %.1f ms, p95 %.1f ms, max %.1f ms per frame (%d re-renders in 100 frames)\n",
                cached[50], cached[95], cached.back(), renders);
    std::printf("goal: <= 16 ms per frame\n");
    if (argc > 1) {
        t0 = now_ms();
        Document real(QString::fromStdString(argv[1]));
        std::printf("load %s: %.0f ms (%zu markings, %zu junctions)\n", argv[1], now_ms() - t0, real.lines().size(), real.junctions().size());
    }
    std::filesystem::remove_all(dir);
    return 0;
}
