// lanemap-editor MAP.sqlite [--imagery FILE ...] [--report REPORT.geojson] [--screenshot OUT.png [--center LAT,LON] [--zoom Z] [--size WxH]]
#include "main_window.hpp"

#include "lanemap/map/error.hpp"

#include <QApplication>
#include <QFileInfo>
#include <QImage>
#include <QMessageBox>

#include <cmath>
#include <numbers>
#include <optional>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>
#include <unistd.h>

using namespace lanemap::editor;

namespace {

[[noreturn]] void fail(const std::string& msg, int code = 1) {
    std::fprintf(stderr, "lanemap: error: %s\n", msg.c_str());
    std::exit(code);
}

const char* kUsage =
    "Usage: lanemap-editor MAP.sqlite [--imagery FILE]... [--report REPORT.geojson] [--center LAT,LON] [--zoom Z]\n"
    "                      [--screenshot OUT.png [--size WxH]]\n\n"
    "Hand-correct a lane map over aerial imagery: any raster GDAL reads (GeoTIFF, a JPEG or PNG with its\n"
    "world file and a .prj beside it, a GDAL WMS/TMS description of a tile cache). --imagery is repeatable,\n"
    "each file a layer, the last on top; File > Open Imagery adds more. --report draws a drive's findings\n"
    "(lanemap localize --report: where the map's lines lie off the paint the camera saw) as a layer of\n"
    "places to check. --center and --zoom (web map zoom level; 20 is about 0.1 m per pixel) choose the\n"
    "first view, default the whole map. With --screenshot the view is rendered to a PNG without a window.\n";

} // namespace

int main(int argc, char** argv) {
    std::string map, shot, center, report;
    std::vector<std::string> imagery;
    double zoom = -1;
    int w = 1280, h = 800;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char* what) -> std::string {
            if (i + 1 >= argc) fail(std::string("missing value for ") + what);
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--imagery") imagery.push_back(value("--imagery"));
        else if (a == "--report") report = value("--report");
        else if (a == "--screenshot") shot = value("--screenshot");
        else if (a == "--center") center = value("--center");
        else if (a == "--zoom") {
            const std::string z = value("--zoom");
            zoom = std::atof(z.c_str());
            if (!(zoom > 0 && zoom < 30)) fail("--zoom '" + z + "' is not a zoom level (1..29)");
        } else if (a == "--size") {
            const std::string s = value("--size");
            if (std::sscanf(s.c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16 || w > 10000 || h > 10000) fail("--size '" + s + "' is not WxH");
        } else if (!a.empty() && a[0] == '-') fail("unknown option '" + a + "' (see --help)");
        else if (map.empty()) map = a;
        else fail("more than one MAP given");
    }
    if (map.empty()) fail("no MAP.sqlite given (see --help)");
    // A screenshot needs no display.
    if (!shot.empty() && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    // Qt wants a private runtime directory; headless machines (CI, ssh) often have none.
    if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
        const auto dir = std::filesystem::temp_directory_path() / ("lanemap-runtime-" + std::to_string(::getuid()));
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);
        std::filesystem::permissions(dir, std::filesystem::perms::owner_all, ec);
        qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir.string()));
    }
    QApplication app(argc, argv);
    try {
        if (!QFileInfo::exists(QString::fromStdString(map))) throw lanemap::InputError("map '" + map + "' does not exist");
        auto doc = std::make_unique<Document>(QString::fromStdString(map));
        std::vector<std::unique_ptr<Imagery>> images;
        for (const auto& path : imagery) images.push_back(std::make_unique<Imagery>(QString::fromStdString(path), doc->projection()));
        // A drive's report of places where the map lies off the paint (lanemap localize --report).
        std::vector<Finding> findings;
        if (!report.empty()) findings = read_findings(QString::fromStdString(report), doc->projection());
        // The view --center and --zoom ask for (the window's first view too): a centre in local
        // metres and metres per pixel (web map zoom 20 is about 0.1 m at the equator).
        std::optional<QPointF> centre;
        if (!center.empty()) {
            double lat, lon;
            if (std::sscanf(center.c_str(), "%lf,%lf", &lat, &lon) != 2 || !(std::abs(lat) <= 90 && std::abs(lon) <= 180))
                throw lanemap::InputError("--center '" + center + "' is not LAT,LON");
            const auto p = doc->projection().forward({lon, lat});
            centre = QPointF(p.x, p.y);
            if (zoom < 0) zoom = 18;
        }
        const lanemap::LocalProjection& projection = doc->projection(); // the document's, wherever it moves
        auto metres_per_px_at = [&](QPointF c) {
            const double lat = projection.reverse({c.x(), c.y()}).lat;
            return 156543.03392 * std::cos(lat * std::numbers::pi / 180) / std::pow(2.0, zoom);
        };
        if (!shot.empty()) {
            ViewState v;
            v.size = QSize(w, h);
            const QRectF b = doc->bounds();
            v.centre = centre.value_or(b.center());
            v.metres_per_px = zoom > 0 ? metres_per_px_at(v.centre) : std::max(b.width() / (w * 0.9), b.height() / (h * 0.9));
            QImage out(v.size, QImage::Format_ARGB32);
            QPainter p(&out);
            Layers layers;
            for (const auto& im : images) layers.imagery.push_back(ImageryLayer::of(*im));
            render(p, *doc, v, layers, doc->roads(), findings);
            draw_attribution(p, v.size, doc->attribution());
            draw_scale_bar(p, v.size, v.metres_per_px);
            p.end();
            // Atomic: a temporary beside the target, renamed when complete.
            const std::string tmp = (std::filesystem::path(shot).parent_path() / ("." + std::filesystem::path(shot).filename().string() + ".tmp.png")).string();
            if (!out.save(QString::fromStdString(tmp), "PNG")) throw lanemap::Error("cannot write '" + shot + "'");
            std::filesystem::rename(tmp, shot);
            std::fprintf(stderr, "lanemap: %s: %dx%d at %.3f m per pixel\n", shot.c_str(), w, h, v.metres_per_px);
            return 0;
        }
        offer_recovery(*doc, nullptr);
        // On the heap: File > Open replaces the window with a new one, and each goes when closed.
        auto* win = new MainWindow(std::move(doc), std::move(images), std::move(findings));
        win->setAttribute(Qt::WA_DeleteOnClose);
        win->show();
        if (centre || zoom > 0) {
            const QPointF c = centre.value_or(win->document().bounds().center());
            win->map()->zoom_to(c, metres_per_px_at(c));
        }
        return app.exec();
    } catch (const lanemap::Error& e) {
        fail(e.what());
    } catch (const std::exception& e) {
        fail(std::string("internal: ") + e.what(), 2);
    }
}
