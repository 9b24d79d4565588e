#include "lanemap/editor/findings.hpp"

#include "lanemap/map/error.hpp"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>

namespace lanemap::editor {

std::vector<Finding> read_findings(const QString& path, const LocalProjection& proj) {
    const std::string name = path.toStdString();
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) throw InputError("report '" + name + "' cannot be read");
    QJsonParseError err{};
    const QJsonDocument doc = QJsonDocument::fromJson(f.readAll(), &err);
    if (err.error != QJsonParseError::NoError) throw InputError("report '" + name + "' is not JSON: " + err.errorString().toStdString());
    const QJsonObject root = doc.object();
    if (root.value("type").toString() != "FeatureCollection" || !root.value("features").isArray())
        throw InputError("report '" + name + "' is not a GeoJSON FeatureCollection");
    std::vector<Finding> out;
    int k = 0;
    for (const auto& fv : root.value("features").toArray()) {
        ++k;
        const QJsonObject feat = fv.toObject(), props = feat.value("properties").toObject(), geom = feat.value("geometry").toObject();
        if (geom.value("type").toString() != "LineString") continue; // only stretches are drawn
        Finding fd;
        fd.kind = props.value("kind").toString();
        fd.note = props.value("note").toString();
        fd.offset_m = props.value("offset_m").toDouble();
        fd.from_frame = props.value("from_frame").toInt(), fd.to_frame = props.value("to_frame").toInt();
        for (const auto& cv : geom.value("coordinates").toArray()) {
            const QJsonArray c = cv.toArray();
            const double lon = c.at(0).toDouble(NAN), lat = c.at(1).toDouble(NAN);
            if (c.size() < 2 || !(std::fabs(lat) < 90 && std::fabs(lon) <= 180))
                throw InputError("report '" + name + "': feature " + std::to_string(k) + " has a coordinate that is not lon, lat in degrees");
            const Point2 p = proj.forward({lon, lat});
            fd.path.push_back({p.x, p.y});
        }
        if (fd.path.size() >= 2) out.push_back(std::move(fd));
    }
    return out;
}

} // namespace lanemap::editor
