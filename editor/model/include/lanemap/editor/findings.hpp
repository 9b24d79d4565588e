#pragma once
// Places to check from a drive: the GeoJSON report of `lanemap localize --report` (stretches where
// the map's lines lie off the paint the camera saw), read for the editor as a layer over the map.
#include "lanemap/map/projection.hpp"

#include <QPointF>
#include <QString>
#include <QVector>

#include <vector>

namespace lanemap::editor {

struct Finding {
    QString kind;              ///< "map_offset"
    QString note;              ///< e.g. "the map's lines lie 97 cm left of the paint seen"
    double offset_m = 0;       ///< metres, the lines left of the paint positive
    int from_frame = 0, to_frame = 0;
    QVector<QPointF> path;     ///< along the drive, local metres of `projection`
};

/// Reads a findings report (a GeoJSON FeatureCollection of LineStrings with the properties localize
/// writes). Throws lanemap::InputError naming the file when it is not one.
std::vector<Finding> read_findings(const QString& path, const LocalProjection& projection);

} // namespace lanemap::editor
