// The editor's rendering without a window: the sample town is drawn, and the Las Vegas roads (generated
// from their GeoJSON) fall on the roads of their own aerial image (smooth pavement, not roofs and trees).
#include "imagery.hpp"
#include "lanemap/generator/generate.hpp"
#include "lanemap/generator/vector_import.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/store.hpp"
#include "renderer.hpp"

#include <QGuiApplication>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

namespace {

using namespace lanemap;
using namespace lanemap::editor;
namespace fs = std::filesystem;

fs::path temp_dir(const char* name) {
    auto d = fs::temp_directory_path() / ("lanemap-render-" + std::to_string(::getpid()) + name);
    fs::create_directories(d);
    return d;
}

/// The sample town's map generated into `dir`; returns its path.
std::string town_map_in(const fs::path& dir) {
    gen::GenerateOptions o;
    o.input = std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm";
    o.output = (dir / "town.sqlite").string();
    gen::generate(o);
    return o.output;
}

TEST(EditorRender, SampleTownIsDrawn) {
    const auto dir = temp_dir("town");
    Document doc(QString::fromStdString(town_map_in(dir)));
    ViewState v;
    v.centre = doc.bounds().center();
    v.metres_per_px = doc.bounds().width() / 1200;
    QImage img(v.size, QImage::Format_ARGB32);
    QPainter p(&img);
    render(p, doc, v, Layers{}, doc.roads());
    p.end();
    long bright = 0;
    std::set<QRgb> colours;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QRgb c = img.pixel(x, y);
            colours.insert(c);
            bright += qGray(c) > 150;
        }
    EXPECT_GT(colours.size(), 20u);
    EXPECT_GT(bright, 2000); // the marking lines
    fs::remove_all(dir);
}

// Mean gradient of the imagery under the drawn marking pixels, relative to the whole image.
double roughness_under_lines(const Document& doc, const Imagery& im, QPointF shift) {
    ViewState v;
    v.size = QSize(800, 800);
    v.centre = doc.bounds().center() + shift;
    v.metres_per_px = 0.3;
    const QRectF area(v.to_local(QPointF(0, v.size.height())), v.to_local(QPointF(v.size.width(), 0)));
    const QImage base = im.view(area.normalized(), v.size);
    Layers only_markings;
    only_markings.roads.visible = only_markings.junctions.visible = false;
    QImage lines(v.size, QImage::Format_ARGB32);
    lines.fill(Qt::black);
    QPainter p(&lines);
    render(p, doc, v, only_markings, {});
    p.end();
    double under = 0, all = 0;
    long n_under = 0, n_all = 0;
    for (int y = 1; y < v.size.height() - 1; ++y)
        for (int x = 1; x < v.size.width() - 1; ++x) {
            if (qAlpha(base.pixel(x, y)) == 0 || qAlpha(base.pixel(x + 1, y)) == 0 || qAlpha(base.pixel(x, y + 1)) == 0) continue;
            const double g = std::hypot(qGray(base.pixel(x + 1, y)) - qGray(base.pixel(x - 1, y)), qGray(base.pixel(x, y + 1)) - qGray(base.pixel(x, y - 1)));
            (void)g;
            // Pavement: the local standard deviation of the grey levels in a 7x7 window is low.
            double sum = 0, sum2 = 0;
            int cnt = 0;
            for (int dy = -3; dy <= 3; ++dy)
                for (int dx = -3; dx <= 3; ++dx) {
                    const int xx = std::clamp(x + dx, 0, v.size.width() - 1), yy = std::clamp(y + dy, 0, v.size.height() - 1);
                    const double gv = qGray(base.pixel(xx, yy));
                    sum += gv, sum2 += gv * gv, ++cnt;
                }
            const double sd = std::sqrt(std::max(0.0, sum2 / cnt - (sum / cnt) * (sum / cnt)));
            all += sd, ++n_all;
            if (y < v.size.height() - 30 && qGray(lines.pixel(x, y)) > 100) under += sd, ++n_under;
        }
    EXPECT_GT(n_under, 1000);
    return (under / std::max(1L, n_under)) / (all / std::max(1L, n_all));
}

TEST(EditorRender, LasVegasLinesFallOnTheRoads) {
    const fs::path lv = fs::path(LANEMAP_DATA_DIR) / "imagery" / "las-vegas";
    if (!fs::exists(lv / "roads.geojson")) GTEST_SKIP() << "no Las Vegas imagery at " << lv << " (shared data missing)";
    const auto dir = temp_dir("lv");
    const std::string osm = (dir / "roads.osm").string();
    gen::vector_to_osm((lv / "roads.geojson").string(),
                       {gen::parse_field_mapping("lane_number=lanes"), gen::parse_field_mapping("road_type=highway:5=residential,3=secondary,4=tertiary"),
                        gen::parse_field_mapping("one_way_ty=oneway:1=yes,2=no")},
                       {{"highway", "residential"}}, osm);
    gen::GenerateOptions o;
    o.input = osm, o.output = (dir / "lv.sqlite").string(), o.clip = false;
    gen::generate(o);
    Document doc(QString::fromStdString(o.output));
    const Imagery im(QString::fromStdString((lv / "road_mask_input.tif").string()), doc.projection());
    // The lines lie over the image (georeferencing agrees) and on pavement: the imagery under them is
    // smoother than the image on average (measured 0.55). Moving them 25 m aside barely changes that
    // here (0.58: vacant desert lots and lawns are smooth too), so the placement itself is checked
    // against the source centrelines, which lie exactly over the image.
    const double on = roughness_under_lines(doc, im, {0, 0});
    std::printf("imagery roughness under the lines: %.2f of the image's\n", on);
    EXPECT_LT(on, 0.75);
    const Store store = Store::open(o.output);
    const std::vector<QVector<QPointF>>& centres = doc.roads();
    double worst = 0;
    store.for_each_marking([&](const Marking& m) {
        for (const auto& ll : m.geometry) {
            const auto q = doc.projection().forward(ll);
            double best = 1e9;
            for (const auto& c : centres)
                for (int i = 1; i < c.size(); ++i) best = std::min(best, distance_to_segment({q.x, q.y}, {c[i - 1].x(), c[i - 1].y()}, {c[i].x(), c[i].y()}));
            worst = std::max(worst, best);
        }
    });
    std::printf("farthest marking vertex from its road's centreline: %.2f m\n", worst);
    EXPECT_LT(worst, 8.0); // half of the widest carriageway with parking and margins
    fs::remove_all(dir);
}


// An offline tile cache (a folder of z/x/y.png, as tile tools and caches lay it out) opened through a
// GDAL WMS description with a file:// URL: each tile drawn where it lies on the map, the map's own
// projection and the tiles' web mercator agreeing to a pixel.
TEST(EditorRender, XyzTileCacheThroughGdal) {
    const auto dir = temp_dir("tiles");
    Document doc(QString::fromStdString(town_map_in(dir)));
    const QRectF b = doc.bounds();
    constexpr int z = 16;
    const double n = std::pow(2.0, z);
    auto tile_of = [&](QPointF local) {
        const LonLat ll = doc.projection().reverse({local.x(), local.y()});
        const double lat = ll.lat * M_PI / 180;
        return QPointF((ll.lon + 180) / 360 * n, (1 - std::asinh(std::tan(lat)) / M_PI) / 2 * n);
    };
    const QPointF t0 = tile_of(b.topLeft()), t1 = tile_of(b.bottomRight());
    // Tiles in a checkerboard of two greys, so that a shifted drawing shows.
    auto grey = [](int x, int y) { return (x + y) % 2 ? 60 : 200; };
    const int x0 = static_cast<int>(std::min(t0.x(), t1.x())), x1 = static_cast<int>(std::max(t0.x(), t1.x()));
    const int y0 = static_cast<int>(std::min(t0.y(), t1.y())), y1 = static_cast<int>(std::max(t0.y(), t1.y()));
    for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y) {
            fs::create_directories(dir / "cache" / std::to_string(z) / std::to_string(x));
            QImage tile(256, 256, QImage::Format_RGB32);
            tile.fill(QColor(grey(x, y), grey(x, y), grey(x, y)));
            ASSERT_TRUE(tile.save(QString::fromStdString((dir / "cache" / std::to_string(z) / std::to_string(x) / (std::to_string(y) + ".png")).string())));
        }
    const std::string xml = (dir / "tiles.xml").string();
    std::ofstream(xml) << "<GDAL_WMS><Service name=\"TMS\"><ServerUrl>file://" << (dir / "cache").string()
                       << "/${z}/${x}/${y}.png</ServerUrl></Service><DataWindow><UpperLeftX>-20037508.34</UpperLeftX>"
                          "<UpperLeftY>20037508.34</UpperLeftY><LowerRightX>20037508.34</LowerRightX><LowerRightY>-20037508.34</LowerRightY>"
                       << "<TileLevel>" << z << "</TileLevel><TileCountX>1</TileCountX><TileCountY>1</TileCountY><YOrigin>top</YOrigin></DataWindow>"
                          "<Projection>EPSG:3857</Projection><BlockSizeX>256</BlockSizeX><BlockSizeY>256</BlockSizeY><BandsCount>3</BandsCount></GDAL_WMS>\n";
    const Imagery im(QString::fromStdString(xml), doc.projection());
    ViewState v;
    v.size = QSize(600, 400);
    v.centre = b.center();
    v.metres_per_px = 1.0;
    const QRectF area(v.to_local(QPointF(0, v.size.height())), v.to_local(QPointF(v.size.width(), 0)));
    const QImage img = im.view(area.normalized(), v.size);
    int right = 0, checked = 0;
    for (int py = 10; py < v.size.height(); py += 37)
        for (int px = 10; px < v.size.width(); px += 41) {
            const QPointF t = tile_of(v.to_local(QPointF(px + 0.5, py + 0.5)));
            // Away from tile edges (2 px), where a pixel could be either tile.
            const double fx = (t.x() - std::floor(t.x())) * 256, fy = (t.y() - std::floor(t.y())) * 256;
            if (fx < 2 || fx > 254 || fy < 2 || fy > 254) continue;
            const int want = grey(static_cast<int>(std::floor(t.x())), static_cast<int>(std::floor(t.y())));
            ++checked;
            right += std::abs(qRed(img.pixel(px, py)) - want) <= 3;
        }
    EXPECT_GT(checked, 100);
    EXPECT_EQ(right, checked) << "tiles drawn off their place";
    fs::remove_all(dir);
}

} // namespace

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
