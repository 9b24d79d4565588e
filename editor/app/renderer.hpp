#pragma once
// Draws a Document (and an imagery layer) into any QPainter: the editor's view and its --screenshot.
#include "imagery.hpp"
#include "lanemap/editor/document.hpp"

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

struct Layers {
    Layer imagery, roads, markings, junctions{true, 0.35};
};

/// Paints the layers: imagery (reprojected), OSM roads, markings (border white, middle yellow;
/// dashed, double and mixed styles drawn as such), junction areas coloured by review status, the
/// selection, and the attribution.
void render(QPainter& p, const Document& doc, const Imagery* imagery, const ViewState& view, const Layers& layers,
            const std::vector<QVector<QPointF>>& roads);

/// The OSM centrelines of the map (local metres), for the roads layer.
std::vector<QVector<QPointF>> load_roads(const Document& doc);

} // namespace lanemap::editor
