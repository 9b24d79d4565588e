#include "imagery.hpp"

#include "lanemap/map/error.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>

#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <array>
#include <string>
#include <cmath>
#include <vector>

namespace lanemap::editor {

struct Imagery::Impl {
    GDALDatasetH ds = nullptr;
    std::array<double, 6> gt{};
    std::array<double, 6> inv{};
    OGRCoordinateTransformationH to_raster = nullptr; ///< lon/lat -> raster CRS (null: the raster is lon/lat)
    OGRCoordinateTransformationH from_raster = nullptr; ///< and back
    const LocalProjection* proj = nullptr;
    int bands = 1, width = 0, height = 0;
    std::array<double, 3> lo{0, 0, 0}, hi{255, 255, 255};

    // Raster pixel coordinates of a local point.
    bool raster_xy(QPointF local, double* px, double* py) const {
        const LonLat ll = proj->reverse({local.x(), local.y()});
        double x = ll.lon, y = ll.lat, z = 0;
        if (to_raster && !OCTTransform(to_raster, 1, &x, &y, &z)) return false;
        *px = inv[0] + inv[1] * x + inv[2] * y;
        *py = inv[3] + inv[4] * x + inv[5] * y;
        return true;
    }
};

Imagery::Imagery(const QString& path, const LocalProjection& projection) : impl_(std::make_unique<Impl>()), path_(path) {
    GDALAllRegister();
    // GDAL's own messages would be a second stderr line: its last message goes into our error instead.
    CPLSetErrorHandler(CPLQuietErrorHandler);
    auto& m = *impl_;
    m.proj = &projection;
    m.ds = GDALOpen(path.toStdString().c_str(), GA_ReadOnly);
    if (!m.ds) throw InputError("cannot open imagery '" + path.toStdString() + "': " + CPLGetLastErrorMsg());
    // A constructor that throws runs no destructor: what is open so far is closed here.
    struct Guard {
        Impl& m;
        bool armed = true;
        ~Guard() {
            if (!armed) return;
            if (m.to_raster) OCTDestroyCoordinateTransformation(m.to_raster), m.to_raster = nullptr;
            if (m.from_raster) OCTDestroyCoordinateTransformation(m.from_raster), m.from_raster = nullptr;
            if (m.ds) GDALClose(m.ds), m.ds = nullptr;
        }
    } guard{m};
    if (GDALGetGeoTransform(m.ds, m.gt.data()) != CE_None) throw InputError("imagery '" + path.toStdString() + "' has no georeferencing");
    if (!GDALInvGeoTransform(m.gt.data(), m.inv.data())) throw InputError("imagery '" + path.toStdString() + "' has a degenerate geotransform");
    m.width = GDALGetRasterXSize(m.ds), m.height = GDALGetRasterYSize(m.ds);
    m.bands = std::min(3, GDALGetRasterCount(m.ds));
    if (m.bands == 2) m.bands = 1;
    std::string wkt = GDALGetProjectionRef(m.ds) ? GDALGetProjectionRef(m.ds) : "";
    if (wkt.empty()) {
        // A world file (.jgw, .pgw, .tfw, .wld) carries no coordinate system; GIS keep it in a .prj
        // of the same name beside the image (ESRI's convention), which GDAL does not read for us.
        const QFileInfo fi(path);
        const QString prj = fi.dir().filePath(fi.completeBaseName() + ".prj");
        QFile f(prj);
        if (f.open(QIODevice::ReadOnly)) {
            const QByteArray text = f.readAll().trimmed();
            OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
            char* out = nullptr;
            if (OSRSetFromUserInput(srs, text.constData()) == OGRERR_NONE && OSRExportToWkt(srs, &out) == OGRERR_NONE && out) wkt = out;
            CPLFree(out);
            OSRDestroySpatialReference(srs);
            if (wkt.empty()) throw InputError("imagery '" + path.toStdString() + "': cannot read the coordinate system in '" + prj.toStdString() + "'");
        }
    }
    OGRSpatialReferenceH wgs84 = OSRNewSpatialReference(nullptr);
    OSRImportFromEPSG(wgs84, 4326);
    OSRSetAxisMappingStrategy(wgs84, OAMS_TRADITIONAL_GIS_ORDER);
    if (!wkt.empty()) {
        OGRSpatialReferenceH srs = OSRNewSpatialReference(wkt.c_str());
        OSRSetAxisMappingStrategy(srs, OAMS_TRADITIONAL_GIS_ORDER);
        if (!OSRIsSame(srs, wgs84)) m.to_raster = OCTNewCoordinateTransformation(wgs84, srs), m.from_raster = OCTNewCoordinateTransformation(srs, wgs84);
        OSRDestroySpatialReference(srs);
    } else {
        // No coordinate system: longitudes and latitudes if the corners are such, else unknown.
        for (const double px : {0.0, static_cast<double>(m.width)})
            for (const double py : {0.0, static_cast<double>(m.height)}) {
                double x = 0, y = 0;
                GDALApplyGeoTransform(m.gt.data(), px, py, &x, &y);
                if (!(std::abs(x) <= 180 && std::abs(y) <= 90)) {
                    OSRDestroySpatialReference(wgs84);
                    throw InputError("imagery '" + path.toStdString() + "' has no coordinate system and its coordinates are not degrees (a world file needs a .prj of the same name beside it)");
                }
            }
    }
    OSRDestroySpatialReference(wgs84);
    // Contrast: bytes as they are; anything wider stretched from its 2nd to 98th percentile.
    for (int b = 0; b < m.bands; ++b) {
        GDALRasterBandH band = GDALGetRasterBand(m.ds, b + 1);
        if (GDALGetRasterDataType(band) == GDT_Byte) continue;
        double mn, mx, mean, sd;
        if (GDALGetRasterStatistics(band, TRUE, TRUE, &mn, &mx, &mean, &sd) != CE_None || !(mx > mn)) continue;
        std::vector<GUIntBig> hist(1024);
        if (GDALGetRasterHistogramEx(band, mn, mx, 1024, hist.data(), FALSE, TRUE, nullptr, nullptr) != CE_None) continue;
        GUIntBig total = 0;
        for (auto h : hist) total += h;
        GUIntBig acc = 0;
        double p2 = mn, p98 = mx;
        bool got2 = false;
        for (int i = 0; i < 1024; ++i) {
            acc += hist[static_cast<std::size_t>(i)];
            const double v = mn + (mx - mn) * (i + 0.5) / 1024;
            if (!got2 && acc >= total * 0.02) p2 = v, got2 = true;
            if (acc >= total * 0.98) {
                p98 = v;
                break;
            }
        }
        m.lo[static_cast<std::size_t>(b)] = p2, m.hi[static_cast<std::size_t>(b)] = std::max(p98, p2 + 1e-9);
    }
    guard.armed = false;
}

Imagery::~Imagery() {
    if (impl_->to_raster) OCTDestroyCoordinateTransformation(impl_->to_raster);
    if (impl_->from_raster) OCTDestroyCoordinateTransformation(impl_->from_raster);
    if (impl_->ds) GDALClose(impl_->ds);
}

QRectF Imagery::bounds() const {
    const auto& m = *impl_;
    auto gt = m.gt; // GDALApplyGeoTransform takes it non-const
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    constexpr int n = 16;
    for (int k = 0; k <= 4 * n; ++k) {
        // Around the raster's edge, n points a side.
        const int side = std::min(k / n, 3), i = k - side * n;
        const double t = static_cast<double>(i) / n;
        const double px = side == 0 ? t * m.width : side == 1 ? m.width : side == 2 ? (1 - t) * m.width : 0;
        const double py = side == 0 ? 0 : side == 1 ? t * m.height : side == 2 ? m.height : (1 - t) * m.height;
        double x = 0, y = 0, z = 0;
        GDALApplyGeoTransform(gt.data(), px, py, &x, &y);
        if (m.from_raster && !OCTTransform(m.from_raster, 1, &x, &y, &z)) continue;
        const auto q = m.proj->forward({x, y});
        x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    }
    return x1 >= x0 ? QRectF(QPointF(x0, y0), QPointF(x1, y1)) : QRectF();
}

QImage Imagery::view(const QRectF& area, QSize size) const {
    const auto& m = *impl_;
    QImage img(size, QImage::Format_ARGB32);
    img.fill(Qt::transparent);
    // Raster coordinates on a grid every 8 px (exact), interpolated in between.
    constexpr int step = 8;
    const int gw = size.width() / step + 2, gh = size.height() / step + 2;
    std::vector<double> gx(static_cast<std::size_t>(gw) * gh), gy(gx.size());
    std::vector<char> ok(gx.size());
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (int j = 0; j < gh; ++j)
        for (int i = 0; i < gw; ++i) {
            const QPointF local(area.left() + area.width() * (i * step) / size.width(), area.bottom() - area.height() * (j * step) / size.height());
            double px = 0, py = 0;
            const std::size_t k = static_cast<std::size_t>(j) * gw + i;
            ok[k] = m.raster_xy(local, &px, &py);
            gx[k] = px, gy[k] = py;
            if (ok[k]) xmin = std::min(xmin, px), xmax = std::max(xmax, px), ymin = std::min(ymin, py), ymax = std::max(ymax, py);
        }
    // The raster window the view needs, read once at about the view's resolution (GDAL picks the
    // overview; averaging when shrinking).
    const int x0 = std::clamp(static_cast<int>(std::floor(xmin)) - 1, 0, m.width), x1 = std::clamp(static_cast<int>(std::ceil(xmax)) + 1, 0, m.width);
    const int y0 = std::clamp(static_cast<int>(std::floor(ymin)) - 1, 0, m.height), y1 = std::clamp(static_cast<int>(std::ceil(ymax)) + 1, 0, m.height);
    if (x1 <= x0 || y1 <= y0) return img;
    const double shrink = std::max(1.0, std::max((x1 - x0) / static_cast<double>(size.width()), (y1 - y0) / static_cast<double>(size.height())));
    const int bw = std::max(1, static_cast<int>((x1 - x0) / shrink)), bh = std::max(1, static_cast<int>((y1 - y0) / shrink));
    std::vector<float> buf(static_cast<std::size_t>(bw) * bh * m.bands);
    GDALRasterIOExtraArg extra;
    INIT_RASTERIO_EXTRA_ARG(extra);
    extra.eResampleAlg = shrink > 1.5 ? GRIORA_Average : GRIORA_Bilinear;
    for (int b = 0; b < m.bands; ++b) {
        GDALRasterBandH band = GDALGetRasterBand(m.ds, b + 1);
        if (GDALRasterIOEx(band, GF_Read, x0, y0, x1 - x0, y1 - y0, buf.data() + static_cast<std::size_t>(b) * bw * bh, bw, bh, GDT_Float32, 0, 0, &extra) != CE_None)
            return img;
    }
    for (int v = 0; v < size.height(); ++v) {
        auto* line = reinterpret_cast<QRgb*>(img.scanLine(v));
        const int j = v / step;
        const double fv = static_cast<double>(v % step) / step;
        for (int u = 0; u < size.width(); ++u) {
            const int i = u / step;
            const double fu = static_cast<double>(u % step) / step;
            const std::size_t k00 = static_cast<std::size_t>(j) * gw + i, k01 = k00 + 1, k10 = k00 + gw, k11 = k10 + 1;
            if (!(ok[k00] && ok[k01] && ok[k10] && ok[k11])) continue;
            const double px = (1 - fv) * ((1 - fu) * gx[k00] + fu * gx[k01]) + fv * ((1 - fu) * gx[k10] + fu * gx[k11]);
            const double py = (1 - fv) * ((1 - fu) * gy[k00] + fu * gy[k01]) + fv * ((1 - fu) * gy[k10] + fu * gy[k11]);
            const int bx = static_cast<int>((px - x0) / shrink), by = static_cast<int>((py - y0) / shrink);
            if (px < x0 || py < y0 || bx < 0 || by < 0 || bx >= bw || by >= bh || px >= x1 || py >= y1) continue;
            int c[3];
            for (int b = 0; b < m.bands; ++b) {
                const double val = buf[static_cast<std::size_t>(b) * bw * bh + static_cast<std::size_t>(by) * bw + bx];
                c[b] = std::clamp(static_cast<int>(255 * (val - m.lo[static_cast<std::size_t>(b)]) / (m.hi[static_cast<std::size_t>(b)] - m.lo[static_cast<std::size_t>(b)])), 0, 255);
            }
            line[u] = m.bands >= 3 ? qRgb(c[0], c[1], c[2]) : qRgb(c[0], c[0], c[0]);
        }
    }
    return img;
}

} // namespace lanemap::editor
