#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <QFileInfo>
#include <QFontMetrics>
#include <QPainterPath>

namespace lanemap::editor {

ImageryLayer ImageryLayer::of(const Imagery& imagery) { return {&imagery, QFileInfo(imagery.path()).fileName(), Layer{}}; }

QPointF ViewState::to_screen(QPointF p) const {
    return {size.width() / 2.0 + (p.x() - centre.x()) / metres_per_px, size.height() / 2.0 - (p.y() - centre.y()) / metres_per_px};
}

QPointF ViewState::to_local(QPointF s) const {
    return {centre.x() + (s.x() - size.width() / 2.0) * metres_per_px, centre.y() - (s.y() - size.height() / 2.0) * metres_per_px};
}

void render(QPainter& p, const Document& doc, const ViewState& v, const Layers& layers,
            const std::vector<QVector<QPointF>>& roads, const std::vector<Finding>& findings) {
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(QRect(QPoint(0, 0), v.size), QColor(40, 44, 52));
    const QRectF area(v.to_local(QPointF(0, v.size.height())), v.to_local(QPointF(v.size.width(), 0)));
    for (const auto& im : layers.imagery) {
        if (!im.source || !im.layer.visible) continue;
        p.setOpacity(im.layer.opacity);
        p.drawImage(QPoint(0, 0), im.source->view(area.normalized(), v.size));
        p.setOpacity(1.0);
    }
    auto path_of = [&](const QVector<QPointF>& pts) {
        QPainterPath path;
        for (int i = 0; i < pts.size(); ++i) i == 0 ? path.moveTo(v.to_screen(pts[i])) : path.lineTo(v.to_screen(pts[i]));
        return path;
    };
    if (layers.junctions.visible) {
        p.setOpacity(layers.junctions.opacity);
        for (const auto& j : doc.junctions()) {
            const QColor c = j.status == ReviewStatus::needs_fix ? QColor(230, 60, 60) : j.status == ReviewStatus::reviewed ? QColor(60, 200, 90) : QColor(240, 170, 40);
            QPainterPath path = path_of(j.polygon);
            path.closeSubpath();
            p.fillPath(path, c);
        }
        p.setOpacity(1.0);
    }
    if (layers.roads.visible) {
        p.setOpacity(layers.roads.opacity);
        p.setPen(QPen(QColor(120, 160, 255), 1.0, Qt::DotLine));
        for (const auto& r : roads) p.drawPath(path_of(r));
        p.setOpacity(1.0);
    }
    if (layers.markings.visible && v.metres_per_px > 0.3) {
        // Zoomed out (lines a few pixels wide, dashes under a few pixels): every visible segment goes
        // into one batch per colour and pattern, drawn without antialiasing in one call each. This is
        // what keeps a frame of 100,000 lines fast; styles still differ (dashes as dots, doubles as one).
        p.setOpacity(layers.markings.opacity);
        p.setRenderHint(QPainter::Antialiasing, false);
        const QRectF screen(QPointF(-10, -10), QSizeF(v.size.width() + 20, v.size.height() + 20));
        std::vector<QLineF> batch[4]; // border solid, middle solid, dashed (either), yellow paint
        std::vector<QLineF> selected;
        for (const auto& [id, l] : doc.lines()) {
            if (l.style == MarkingStyle::none) continue;
            auto& out = doc.selection.contains(id)            ? selected
                        : l.colour == PaintColour::yellow     ? batch[3]
                        : (l.style == MarkingStyle::dashed)   ? batch[2]
                        : l.kind == MarkingKind::middle       ? batch[1]
                                                              : batch[0];
            QPointF a = v.to_screen(l.points[0]);
            for (int i = 1; i < l.points.size(); ++i) {
                const QPointF b = v.to_screen(l.points[i]);
                if (screen.contains(a) || screen.contains(b)) out.emplace_back(a, b);
                a = b;
            }
        }
        const QColor colours[4] = {QColor(250, 250, 250), QColor(200, 200, 200), QColor(220, 220, 220), QColor(255, 200, 0)};
        for (int k = 0; k < 4; ++k) {
            QPen pen(colours[k], 1); // one pixel: paint is narrower than a pixel at these scales
            if (k == 2 && 3.0 / v.metres_per_px >= 4) pen.setDashPattern({3.0 / v.metres_per_px, 9.0 / v.metres_per_px});
            p.setPen(pen);
            p.drawLines(batch[k].data(), static_cast<int>(batch[k].size()));
        }
        p.setPen(QPen(QColor(0, 200, 255), 3));
        p.drawLines(selected.data(), static_cast<int>(selected.size()));
        p.setRenderHint(QPainter::Antialiasing, true);
        p.setOpacity(1.0);
    } else if (layers.markings.visible) {
        p.setOpacity(layers.markings.opacity);
        for (const auto& [id, l] : doc.lines()) {
            const bool sel = doc.selection.contains(id);
            // Paint across the road is drawn at its true size below; here only when selected.
            if (l.across && !sel) continue;
            // In its colour, at its width (0.1-0.3 m; at least 2 px so lines stay visible zoomed out);
            // white lane lines (middle) a shade greyer than edges to tell them apart.
            const double w = std::max(2.0, l.width / v.metres_per_px);
            const QColor c = sel                                 ? QColor(0, 200, 255)
                             : l.colour == PaintColour::yellow   ? QColor(255, 200, 0)
                             : l.kind == MarkingKind::middle     ? QColor(215, 215, 215)
                                                                 : QColor(250, 250, 250);
            const QPainterPath path = path_of(l.points);
            auto stroke = [&](Qt::PenStyle style, double offset_px) {
                QPen pen(c, w, style, Qt::FlatCap);
                if (style == Qt::CustomDashLine) pen.setDashPattern({3.0 / v.metres_per_px / w, 9.0 / v.metres_per_px / w});
                p.setPen(pen);
                if (offset_px == 0) {
                    p.drawPath(path);
                    return;
                }
                // Double lines: the same path shifted by the offset along its normal, per segment.
                for (int i = 1; i < l.points.size(); ++i) {
                    const QPointF a = v.to_screen(l.points[i - 1]), b = v.to_screen(l.points[i]);
                    const QPointF d = b - a;
                    const double n = std::hypot(d.x(), d.y());
                    if (n <= 0) continue;
                    const QPointF o(-d.y() / n * offset_px, d.x() / n * offset_px);
                    p.drawLine(a + o, b + o);
                }
            };
            const double off = std::max(w, 0.1 / v.metres_per_px);
            switch (l.style) {
            case MarkingStyle::solid: stroke(Qt::SolidLine, 0); break;
            case MarkingStyle::dashed: stroke(Qt::CustomDashLine, 0); break;
            case MarkingStyle::double_solid: stroke(Qt::SolidLine, off), stroke(Qt::SolidLine, -off); break;
            case MarkingStyle::solid_dashed: stroke(Qt::SolidLine, off), stroke(Qt::CustomDashLine, -off); break;
            case MarkingStyle::dashed_solid: stroke(Qt::CustomDashLine, off), stroke(Qt::SolidLine, -off); break;
            case MarkingStyle::none:
                p.setPen(QPen(QColor(150, 150, 150), 1.0, Qt::DashDotLine));
                p.drawPath(path);
                break;
            }
            if (sel) {
                p.setPen(Qt::NoPen);
                p.setBrush(QColor(0, 200, 255));
                for (const auto& q : l.points) p.drawEllipse(v.to_screen(q), 3.5, 3.5);
                p.setBrush(Qt::NoBrush);
            }
        }
        p.setOpacity(1.0);
    }
    if (const auto across = layers.markings.visible ? doc.transverse() : std::vector<TransverseItem>{}; !across.empty()) {
        // Paint across the road at its true size: a stop line its depth wide, a zebra as stripes
        // along the road over its band (a wide pen dashed across the road), a signalled crossing as
        // its two edge lines.
        p.setOpacity(layers.markings.opacity);
        const double px = 1.0 / v.metres_per_px;
        for (const auto& t : across) {
            if (t.points.size() < 2) continue;
            const QPointF a = v.to_screen(t.points.front()), b = v.to_screen(t.points.back());
            if (t.style == TransverseStyle::lines) {
                const QPointF d = b - a;
                const double n = std::hypot(d.x(), d.y());
                if (n <= 0) continue;
                const QPointF o(-d.y() / n * t.depth / 2 * px, d.x() / n * t.depth / 2 * px);
                p.setPen(QPen(QColor(250, 250, 250), std::max(1.5, 0.3 * px), Qt::SolidLine, Qt::FlatCap));
                p.drawLine(a + o, b + o);
                p.drawLine(a - o, b - o);
                continue;
            }
            const double w = std::max(2.0, t.depth * px);
            QPen pen(QColor(250, 250, 250), w, Qt::SolidLine, Qt::FlatCap);
            // Dash lengths are in pen widths: 0.5 m stripes, 0.5 m gaps (zebra); 0.5 m / 0.25 m (give way).
            if (t.style == TransverseStyle::zebra && 0.5 * px >= 2) pen.setDashPattern({0.5 * px / w, 0.5 * px / w});
            if (t.style == TransverseStyle::dashed && 0.5 * px >= 2) pen.setDashPattern({0.5 * px / w, 0.25 * px / w});
            p.setPen(pen);
            p.drawLine(a, b);
        }
        p.setOpacity(1.0);
    }
    if (layers.markings.visible && !doc.symbols().empty()) {
        // Arrows and lane symbols at their true size, drawn once a lane is wider than 12 px.
        p.setOpacity(layers.markings.opacity);
        const double px = 1.0 / v.metres_per_px;
        for (const auto& y : doc.symbols()) {
            if (3.0 * px < 12.0) break;
            const double a = y.bearing * std::numbers::pi / 180.0;
            const QPointF u(std::sin(a), std::cos(a)), left(-u.y(), u.x()); // local metres, y north
            auto at = [&](double along, double across) { return v.to_screen(y.at + u * along + left * across); };
            const double L = y.length;
            p.setPen(QPen(QColor(250, 250, 250), std::max(1.5, 0.15 * px), Qt::SolidLine, Qt::FlatCap, Qt::MiterJoin));
            p.setBrush(Qt::NoBrush);
            if (y.kind == SymbolKind::arrow) {
                // The shaft from the tail to the fork, then a branch with a head per turn.
                auto head = [&](QPointF tip, QPointF dir) { // dir in local metres, unit
                    const QPointF side(-dir.y(), dir.x());
                    const QPointF base = tip - dir * (0.22 * L);
                    QPolygonF tri{v.to_screen(tip), v.to_screen(base + side * (0.12 * L)), v.to_screen(base - side * (0.12 * L))};
                    p.setBrush(QColor(250, 250, 250));
                    p.drawPolygon(tri);
                    p.setBrush(Qt::NoBrush);
                };
                const double fork = 0.05 * L;
                p.drawLine(at(-L / 2, 0), at(fork, 0));
                for (const auto& part : y.value.split(';')) {
                    const double sgn = part.contains("right") ? -1.0 : 1.0; // + is left
                    double deg = 0.0;
                    if (part == "through") deg = 0;
                    else if (part.startsWith("slight_") || part.startsWith("merge_to_") || part.startsWith("slide_")) deg = 40;
                    else if (part.startsWith("sharp_")) deg = 120;
                    else if (part == "reverse") deg = 180;
                    else deg = 80;
                    const double r = deg * std::numbers::pi / 180.0;
                    const QPointF dir = u * std::cos(r) + left * (sgn * std::sin(r));
                    if (part == "reverse") {
                        // Back down beside the shaft on the left.
                        const QPointF s0 = y.at + u * fork, s1 = s0 + left * (0.3 * L);
                        p.drawLine(v.to_screen(s0), v.to_screen(s1));
                        p.drawLine(v.to_screen(s1), v.to_screen(s1 - u * (0.25 * L)));
                        head(s1 - u * (0.45 * L), -u);
                        continue;
                    }
                    const double reach = deg == 0 ? L / 2 - fork : 0.35 * L;
                    const QPointF tip = y.at + u * fork + dir * reach;
                    p.drawLine(at(fork, 0), v.to_screen(tip - dir * (0.2 * L)));
                    head(tip, dir);
                }
                continue;
            }
            // Text or symbol along the lane, upright for the driver coming towards it.
            p.save();
            p.translate(v.to_screen(y.at));
            p.rotate(y.bearing);
            if (y.kind == SymbolKind::bus) {
                QFont f = p.font();
                f.setPixelSize(std::max(4, static_cast<int>(L * px / 1.2)));
                f.setBold(true);
                p.setFont(f);
                p.setPen(QColor(250, 250, 250));
                p.drawText(QRectF(-1.5 * px, -L * px / 2, 3.0 * px, L * px), Qt::AlignCenter, y.value);
            } else {
                // A bicycle seen from the side, wheels along the lane.
                const double r = 0.28 * L * px / 1.8;
                const QPointF w1(0, -0.28 * L * px), w2(0, 0.28 * L * px);
                p.drawEllipse(w1, r, r);
                p.drawEllipse(w2, r, r);
                const QPointF seat(0.2 * L * px, 0.05 * L * px), bar(0.25 * L * px, -0.2 * L * px);
                p.drawPolyline(QPolygonF{w2, seat, QPointF(0, 0), w2});
                p.drawPolyline(QPolygonF{QPointF(0, 0), bar, w1});
                p.drawLine(seat, bar);
            }
            p.restore();
        }
        p.setOpacity(1.0);
    }
    if (layers.findings.visible && !findings.empty()) {
        // Under the lines it is about would hide them; over them, a band wide enough to see at any zoom.
        p.setOpacity(layers.findings.opacity);
        const double width = std::max(6.0, 3.0 / v.metres_per_px);
        QFont f = p.font();
        f.setPixelSize(13);
        p.setFont(f);
        std::vector<QRectF> labels; // a label that would cover another is left out (a road driven twice)
        for (const auto& fd : findings) {
            p.setPen(QPen(QColor(220, 40, 200, 110), width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
            p.drawPath(path_of(fd.path));
            const QPointF at = v.to_screen(fd.path[fd.path.size() / 2]) + QPointF(width, -width);
            const QString label = fd.note.isEmpty() ? fd.kind : fd.note;
            const QRectF box(at, QSizeF(QFontMetrics(f).horizontalAdvance(label) + 10, 18));
            if (std::any_of(labels.begin(), labels.end(), [&](const QRectF& o) { return o.intersects(box); })) continue;
            labels.push_back(box);
            p.fillRect(box, QColor(255, 255, 255, 220));
            p.setPen(QColor(150, 0, 130));
            p.drawText(box, Qt::AlignCenter, label);
        }
        p.setOpacity(1.0);
    }
}

void draw_attribution(QPainter& p, QSize size, const QString& attribution) {
    // OpenStreetMap data (and any other source that asks for it) needs its credit wherever it is shown.
    if (attribution.isEmpty()) return;
    QFont f = p.font();
    f.setPixelSize(12);
    p.setFont(f);
    const int w = QFontMetrics(f).horizontalAdvance(attribution) + 12;
    const QRect box(size.width() - w - 5, size.height() - 20, w, 16);
    p.setOpacity(1.0);
    p.fillRect(box, QColor(255, 255, 255, 200));
    p.setPen(Qt::black);
    p.drawText(box, Qt::AlignCenter, attribution);
}

double scale_bar_metres(double metres_per_px, int max_px) {
    if (!(metres_per_px > 0)) return 0;
    const double most = metres_per_px * max_px;
    const double decade = std::pow(10.0, std::floor(std::log10(most)));
    for (const double f : {5.0, 2.0, 1.0})
        if (f * decade <= most) return f * decade;
    return decade;
}

void draw_scale_bar(QPainter& p, QSize size, double metres_per_px) {
    const double m = scale_bar_metres(metres_per_px);
    if (!(m > 0)) return;
    const int px = static_cast<int>(std::lround(m / metres_per_px));
    const QString label = m >= 1000 ? QString("%1 km").arg(m / 1000) : m >= 1 ? QString("%1 m").arg(m) : QString("%1 cm").arg(m * 100);
    QFont f = p.font();
    f.setPixelSize(11);
    p.setFont(f);
    p.setOpacity(1.0);
    const QRect box(6, size.height() - 30, px + 12, 24);
    p.fillRect(box, QColor(255, 255, 255, 200));
    p.setPen(QPen(Qt::black, 2));
    const int y = box.bottom() - 5, x0 = box.left() + 6, x1 = x0 + px;
    p.drawLine(x0, y, x1, y);
    p.drawLine(x0, y - 4, x0, y);
    p.drawLine(x1, y - 4, x1, y);
    p.drawText(QRect(x0, box.top(), px, 14), Qt::AlignCenter, label);
}

bool SceneCache::draw(QPainter& p, const Document& doc, const ViewState& view, const Layers& layers,
                      const std::vector<QVector<QPointF>>& roads, const std::vector<Finding>& findings) {
    const double scale = valid_ ? cached_.metres_per_px / view.metres_per_px : 0;
    // Where the view's corners fall in the cached picture.
    const QPointF a = cached_.to_screen(view.to_local(QPointF(0, 0)));
    const QPointF b = cached_.to_screen(view.to_local(QPointF(view.size.width(), view.size.height())));
    const QRectF source(a, b);
    const bool covers = valid_ && scale > 1 / 1.5 && scale < 1.5 && QRectF(QPointF(0, 0), QSizeF(cached_.size)).contains(source);
    bool rendered = false;
    if (!covers) {
        cached_ = view;
        cached_.size = view.size * 2;
        image_ = QImage(cached_.size, QImage::Format_ARGB32_Premultiplied);
        QPainter cp(&image_);
        render(cp, doc, cached_, layers, roads, findings);
        valid_ = true;
        rendered = true;
    }
    const QPointF a2 = cached_.to_screen(view.to_local(QPointF(0, 0)));
    const QPointF b2 = cached_.to_screen(view.to_local(QPointF(view.size.width(), view.size.height())));
    p.drawImage(QRectF(QPointF(0, 0), QSizeF(view.size)), image_, QRectF(a2, b2));
    return rendered;
}

} // namespace lanemap::editor
