#pragma once
// An aerial imagery layer from any raster GDAL opens, reprojected to the editor's local frame, read
// from the overview matching the view's scale (so a large image pans smoothly) and a window around it;
// 16-bit and other non-byte bands get a 2-98 % contrast stretch.
#include "lanemap/map/projection.hpp"

#include <QImage>
#include <QRectF>
#include <QString>

#include <memory>

namespace lanemap::editor {

class Imagery {
public:
    /// Throws lanemap::InputError when GDAL cannot open the file, it has no georeferencing, or it has
    /// no coordinate system and its coordinates are not longitudes and latitudes (a world file without
    /// its .prj).
    Imagery(const QString& path, const LocalProjection& projection);
    ~Imagery();
    Imagery(const Imagery&) = delete;
    Imagery& operator=(const Imagery&) = delete;

    /// The image for a view: `size` pixels showing local metres `area` (y up).
    QImage view(const QRectF& area, QSize size) const;
    /// The raster's footprint in local metres (its edges sampled, so a rotated or reprojected raster's
    /// box holds all of it); an empty rectangle when no edge point projects.
    QRectF bounds() const;
    const QString& path() const { return path_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    QString path_;
};

} // namespace lanemap::editor
