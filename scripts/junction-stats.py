#!/usr/bin/env python3
"""scripts/junction-stats.py MAP.sqlite [--json]: how long a map's merge and diverge areas are, and
where a motorway or trunk carriageway goes without its edge lines (generator/README.md, "Forks").

- Merge and diverge areas: count, perimeter median, 90th percentile and maximum (metres).
- Edge gaps: along every motorway and trunk road (not their links), every 2 m, is there a border line
  (its own or of a road sharing an end node with it) within its width + 1 m on each side? A run without one on a side,
  outside a real crossing (a junction area of any kind but merge and diverge), is a gap; gaps longer
  than 30 m are counted and the longest is named.
Reads the map through the sqlite3 command-line shell with SpatiaLite (no Python bindings needed).
"""
import bisect
import json
import math
import subprocess
import sys


def query(path, sql):
    out = subprocess.run(["sqlite3", "-batch", "-noheader", "-separator", "\t", path],
                         input="SELECT load_extension('mod_spatialite');\n" + sql, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"lanemap: error: {path}: {out.stderr.strip()}")
    rows = [line.split("\t") for line in out.stdout.splitlines()]
    return rows[1:]  # the load_extension row


def coords(wkt):
    body = wkt[wkt.index("(") :].strip("()")
    return [tuple(float(v) for v in p.split()) for p in body.replace("(", "").replace(")", "").split(",")]


def percentile(values, q):
    if not values:
        return 0.0
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))]


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        sys.exit("lanemap: error: usage: scripts/junction-stats.py MAP.sqlite [--json]")
    path = args[0]
    lat0 = float(query(path, "SELECT avg(ST_Y(ST_Centroid(geom))) FROM roads;")[0][0])
    kx, ky = 111320.0 * math.cos(math.radians(lat0)), 110540.0

    def xy(p):
        return (p[0] * kx, p[1] * ky)

    perim = [float(r[0]) for r in query(path, "SELECT ST_Perimeter(geom, 1) FROM junctions WHERE kind IN ('merge', 'diverge');")]

    # Border segments by road, and each road's neighbours (roads sharing an end node with it): a
    # carriageway's edge may be drawn by the road it splits from or merges into.
    borders = {}
    for road, wkt in query(path, "SELECT road_id, AsText(geom) FROM markings WHERE marking = 'border';"):
        pts = [xy(p) for p in coords(wkt)]
        borders.setdefault(road, []).extend(zip(pts, pts[1:]))
    at_node = {}
    ends = {}
    for road, a, b in query(path, "SELECT id, from_node, to_node FROM roads;"):
        ends[road] = (a, b)
        for n in (a, b):
            at_node.setdefault(n, set()).add(road)
    crossings = []  # real crossings: rings of junction areas that are not merges or diverges
    for (wkt,) in query(path, "SELECT AsText(geom) FROM junctions WHERE kind NOT IN ('merge', 'diverge');"):
        ring = [xy(p) for p in coords(wkt)]
        xs, ys = [p[0] for p in ring], [p[1] for p in ring]
        crossings.append((min(xs), min(ys), max(xs), max(ys), ring))

    def inside(ring, p):
        c = False
        for a, b in zip(ring, ring[1:]):
            if (a[1] > p[1]) != (b[1] > p[1]) and p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]):
                c = not c
        return c

    def in_crossing(p):
        return any(x0 <= p[0] <= x1 and y0 <= p[1] <= y1 and inside(r, p) for x0, y0, x1, y1, r in crossings)

    def dist(p, a, b):
        dx, dy = b[0] - a[0], b[1] - a[1]
        l2 = dx * dx + dy * dy
        t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2))
        return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)

    def has_border(p, n, side, reach, segments):
        # A border within reach on the given side (+1 left, -1 right of the travel direction n).
        for a, b in segments:
            dx, dy = b[0] - a[0], b[1] - a[1]
            l2 = dx * dx + dy * dy
            t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2))
            q = (a[0] + t * dx - p[0], a[1] + t * dy - p[1])
            # the segment's nearest point, on the asked side (beyond 0.3 m of the centre line)
            if math.hypot(q[0], q[1]) <= reach and side * (n[0] * q[1] - n[1] * q[0]) > 0.3:
                return True
        return False

    gaps = []
    roads = query(path, "SELECT id, osm_way_id, width, AsText(geom) FROM roads WHERE highway IN ('motorway', 'trunk');")
    for road, way, width, wkt in roads:
        pts = [xy(p) for p in coords(wkt)]
        # Where lanes part or join, a carriageway's lines lie off its way by up to its width.
        reach = float(width) + 1.0
        near = {road} | at_node.get(ends[road][0], set()) | at_node.get(ends[road][1], set())
        segments = [sg for r in near for sg in borders.get(r, [])]
        run = {1: 0.0, -1: 0.0}
        start = {1: None, -1: None}
        for a, b in zip(pts, pts[1:]):
            seg = math.hypot(b[0] - a[0], b[1] - a[1])
            if seg == 0:
                continue
            n = ((b[0] - a[0]) / seg, (b[1] - a[1]) / seg)
            s = 0.0
            while s < seg:
                p = (a[0] + n[0] * s, a[1] + n[1] * s)
                real = in_crossing(p)
                for side in (1, -1):
                    if not real and not has_border(p, n, side, reach, segments):
                        if run[side] == 0.0:
                            start[side] = p
                        run[side] += 2.0
                    else:
                        if run[side] > 30.0:
                            gaps.append((run[side], way, start[side]))
                        run[side] = 0.0
                s += 2.0
        for side in (1, -1):
            if run[side] > 30.0:
                gaps.append((run[side], way, start[side]))
    gaps.sort(reverse=True)
    result = {
        "merge_diverge_areas": len(perim),
        "perimeter_median_m": round(percentile(perim, 0.5), 1),
        "perimeter_p90_m": round(percentile(perim, 0.9), 1),
        "perimeter_max_m": round(max(perim) if perim else 0.0, 1),
        "motorway_trunk_roads": len(roads),
        "edge_gaps_over_30m": len(gaps),
        "longest_edge_gaps": [{"metres": g[0], "osm_way_id": int(g[1]), "lon": round(g[2][0] / kx, 6), "lat": round(g[2][1] / ky, 6)} for g in gaps[:5]],
    }
    if "--json" in sys.argv:
        print(json.dumps(result))
    else:
        print(f"merge and diverge areas: {result['merge_diverge_areas']}, perimeter median {result['perimeter_median_m']} m, "
              f"p90 {result['perimeter_p90_m']} m, max {result['perimeter_max_m']} m")
        print(f"motorway and trunk roads: {len(roads)}, edge gaps over 30 m outside crossings: {len(gaps)}")
        for g in result["longest_edge_gaps"]:
            print(f"  {g['metres']:.0f} m on way {g['osm_way_id']} from {g['lat']},{g['lon']}")


if __name__ == "__main__":
    main()
