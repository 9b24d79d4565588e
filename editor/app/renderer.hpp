#pragma once
// Draws a Document (and an imagery layer) into any QPainter: the editor's view and its --screenshot.
#include "imagery.hpp"
#include "lanemap/editor/document.hpp"
#include "lanemap/editor/findings.hpp"

#include <QImage>
#include <QPainter>

namespace lanemap::editor {

struct Layer {
    bool visible = true;
    double opacity = 1.0; ///< 0..1
};

struct ViewState {
    QPointF centre;        ///< local metres
    double metres_per_px = 0.2;
    QSize size{1280, 800};
    QPointF to_screen(QPointF p) const;
    QPointF to_local(QPointF s) const;
};

/// One raster of the imagery: the source (owned by the window or the caller), its name in the layer
/// panel (the file's), and how it is shown.
struct ImageryLayer {
    const Imagery* source = nullptr;
    QString name;
    Layer layer;
    /// A layer of `imagery`, shown, named by its file.
    static ImageryLayer of(const Imagery& imagery);
};

struct Layers {
    std::vector<ImageryLayer> imagery; ///< drawn first to last: the last lies on top
    Layer roads, markings, junctions{true, 0.35}, findings{true, 0.8};
};

/// Paints the layers: imagery (reprojected), OSM roads, markings (border white, middle yellow;
/// dashed, double and mixed styles drawn as such), junction areas coloured by review status, the
/// selection, and a drive's findings (places where the map lies off the paint: a wide magenta band
/// along the drive with its note). The attribution is drawn over the finished picture
/// (draw_attribution), not into it: the window shows a part of a larger cached picture, whose corner
/// is off screen.
void render(QPainter& p, const Document& doc, const ViewState& view, const Layers& layers,
            const std::vector<QVector<QPointF>>& roads, const std::vector<Finding>& findings = {});

/// The map source's credit (Document::attribution) in the bottom right corner of a picture of `size`.
void draw_attribution(QPainter& p, QSize size, const QString& attribution);

/// The length of a scale bar for a view of `metres_per_px`: 1, 2 or 5 times a power of ten metres,
/// the longest of them within `max_px` pixels.
double scale_bar_metres(double metres_per_px, int max_px = 150);
/// A scale bar (scale_bar_metres) with its length written over it, in the bottom left corner.
void draw_scale_bar(QPainter& p, QSize size, double metres_per_px);

/// A picture of the scene twice the view's size each way, reused while the view pans and zooms within
/// a factor of 1.5 of it (drawn shifted and scaled), re-rendered when it no longer covers the view,
/// when the document changes (invalidate) or, in the window, once the view has been still for a moment.
/// Frames during pan and zoom then cost a blit, not a render of every line.
class SceneCache {
public:
    /// Draws the scene for `view`. Returns true when it had to render anew.
    bool draw(QPainter& p, const Document& doc, const ViewState& view, const Layers& layers,
              const std::vector<QVector<QPointF>>& roads, const std::vector<Finding>& findings = {});
    void invalidate() { valid_ = false; }

private:
    QImage image_;
    ViewState cached_;
    bool valid_ = false;
};

} // namespace lanemap::editor
