# The map in QGIS (when python3-qgis is installed; skipped otherwise): the layers open from the
# SpatiaLite file with lanemap's default styles from its layer_styles table, and QGIS renders them as
# the paint, in its colours (the town by the US rules: yellow centre lines and left edges of one-way
# roads, the rest white). The picture is left in $LANEMAP_QGIS_SHOT when set.
source "$(dirname "$0")/lib.sh"
cd "$WORK"
"$LANEMAP" generate "$SRC/samples/town.osm" -o town.sqlite -q --country US
check "five default styles in layer_styles: markings, junctions, roads, the paint across the road, the symbols" test "$(sql town.sqlite "SELECT group_concat(f_table_name || '.' || f_geometry_column, ',') FROM (SELECT * FROM layer_styles WHERE useAsDefault AND styleName = 'lanemap' AND f_table_schema IS NULL ORDER BY f_table_name)")" = "junctions.geom,markings.geom,roads.geom,surface_symbols.geom,transverse_markings.geom"
check "  ... each a well-formed QML document" python3 - town.sqlite <<'PY'
import subprocess, sys, xml.etree.ElementTree as ET
out = subprocess.run(["sqlite3", "-batch", "-noheader", sys.argv[1], "SELECT f_table_name, hex(styleQML) FROM layer_styles"], capture_output=True, text=True, check=True).stdout
for line in out.split():
    name, hexq = line.split("|")
    root = ET.fromstring(bytes.fromhex(hexq).decode("utf-8").split("\n", 1)[1])
    assert root.tag == "qgis" and root.find("renderer-v2") is not None, name
PY
PY=/usr/bin/python3
[ -x "$PY" ] && QT_QPA_PLATFORM=offscreen "$PY" -c "import qgis.core" 2>/dev/null || { echo "SKIP: QGIS itself (python3-qgis is not installed)"; finish; }
QT_QPA_PLATFORM=offscreen XDG_RUNTIME_DIR="$WORK" "$PY" - town.sqlite "$WORK/qgis.png" >qgis.log 2>&1 <<'PY'
import sys
from qgis.core import (QgsApplication, QgsVectorLayer, QgsMapSettings, QgsMapRendererParallelJob, QgsRectangle)
from qgis.PyQt.QtCore import QSize
from qgis.PyQt.QtGui import QColor
app = QgsApplication([], False)
app.initQgis()
path, out = sys.argv[1], sys.argv[2]
layers = {}
for table in ("junctions", "markings", "roads", "transverse_markings", "surface_symbols"):
    l = QgsVectorLayer(f"dbname='{path}' table=\"{table}\" (geom)", table, "spatialite")
    assert l.isValid(), table
    layers[table] = l
    print(table, l.featureCount(), l.renderer().type())
assert layers["markings"].renderer().type() == "RuleRenderer", layers["markings"].renderer().type()
assert len(layers["markings"].renderer().rootRule().children()) == 21  # 5 styles x (white, yellow) x (border, middle), and no paint
assert layers["junctions"].renderer().type() == "categorizedSymbol"
assert layers["transverse_markings"].renderer().type() == "RuleRenderer"
assert len(layers["transverse_markings"].renderer().rootRule().children()) == 5
assert layers["surface_symbols"].renderer().type() == "RuleRenderer"
# The arrows turn with the traffic: the marker's angle is bound to bearing_deg.
arrow = layers["surface_symbols"].renderer().rootRule().children()[0].symbol().symbolLayer(0)
prop = arrow.dataDefinedProperties().property(arrow.PropertyAngle)
assert prop.isActive() and prop.field() == "bearing_deg", (prop.isActive(), prop.field())
# The paint across the road and the arrows, close up (0.05 m a pixel) at a stop line: white paint.
f = next(layers["transverse_markings"].getFeatures("\"kind\" = 'stop_line'"))
c = f.geometry().centroid().asPoint()
d = 20 / 111320.0
ms2 = QgsMapSettings()
ms2.setLayers([layers["surface_symbols"], layers["transverse_markings"]])
ms2.setBackgroundColor(QColor(40, 44, 52))
ms2.setOutputSize(QSize(600, 600))
ms2.setDestinationCrs(layers["transverse_markings"].crs())
ms2.setExtent(QgsRectangle(c.x() - d, c.y() - d / 1.5, c.x() + d, c.y() + d / 1.5))
job2 = QgsMapRendererParallelJob(ms2)
job2.start(); job2.waitForFinished()
img2 = job2.renderedImage()
img2.save(out.replace(".png", "-across.png"))
paint = sum(1 for y in range(0, 600, 2) for x in range(0, 600, 2) if QColor(img2.pixel(x, y)).red() > 200 and QColor(img2.pixel(x, y)).blue() > 200)
print("across white", paint)
assert paint > 100, paint
# A view of a stretch of road with both kinds of lines, about 0.1 m a pixel.
ext = layers["markings"].extent()
cx, cy = ext.center().x(), ext.center().y()
ms = QgsMapSettings()
ms.setLayers([layers["markings"], layers["junctions"]])
ms.setBackgroundColor(QColor(40, 44, 52))
ms.setOutputSize(QSize(900, 600))
ms.setExtent(ext)
job = QgsMapRendererParallelJob(ms)
job.start(); job.waitForFinished()
img = job.renderedImage()
img.save(out)
white = yellow = 0
for y in range(0, img.height(), 2):
    for x in range(0, img.width(), 2):
        c = QColor(img.pixel(x, y))
        if c.red() > 200 and c.green() > 200 and c.blue() > 200: white += 1
        if c.red() > 200 and c.green() > 150 and c.blue() < 80: yellow += 1
print("white", white, "yellow", yellow)
assert white > 50 and yellow > 50, (white, yellow)
print("QGIS CHECK PASSED", flush=True)
import os
os._exit(0)  # QGIS's Python bindings may crash tearing the layers down after exitQgis
PY
grep -q "QGIS CHECK PASSED" qgis.log
rc=$?
grep -v "^Warning\|^QStandardPaths\|QGIS CHECK" qgis.log | sed 's/^/  /'
check "QGIS opens the layers with lanemap's styles and draws white and yellow lines" test "$rc" -eq 0
[ -n "${LANEMAP_QGIS_SHOT:-}" ] && cp "$WORK/qgis.png" "$LANEMAP_QGIS_SHOT" && cp "$WORK/qgis-across.png" "${LANEMAP_QGIS_SHOT%.png}-across.png"
finish
