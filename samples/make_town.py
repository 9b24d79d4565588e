#!/usr/bin/env python3
"""Writes samples/town.osm: "Lanemark", a small town authored for lanemap's tests and demo.

Layout in local metres (x east, y north) around 47.0 N, 8.5 E, right-hand traffic:
  - motorway A1 as two one-way carriageways (y=410 eastbound, y=430 westbound), with an on-ramp from
    Hauptstrasse merging into an acceleration lane (2 -> 3 -> 2 lanes) and an off-ramp;
  - Hauptstrasse (primary, north-south on x=0): 4 lanes with lanes:forward/backward north of the
    crossroads, 5 lanes with a bus lane to the south;
  - Bahnhofstrasse (secondary, east-west on y=0, width=7.5, painted cycle lanes): crossroads with
    Hauptstrasse, ends at a roundabout (r=25 m at x=450) with three more arms;
  - Bergstrasse (tertiary, placement:forward=left_of:1, 3 lanes), Schulweg (T-junction), Marktgasse
    (one-way with a contraflow cycle lane), residential streets with parking, a living street.
Run it again after editing; the output is deterministic.
"""
import math
import os
from xml.sax.saxutils import quoteattr

LAT0, LON0 = 47.0, 8.5
M_PER_DEG = 111195.0

nodes = {}      # id -> (lat, lon)
node_at = {}    # rounded (x, y) -> id, so ways that meet share nodes
ways = []       # (id, [node ids], {tags})
node_tags = {}  # node id -> {tags}: signals, signs, crossings
next_node = [1]


def node(x, y):
    key = (round(x, 2), round(y, 2))
    if key in node_at:
        return node_at[key]
    nid = next_node[0]
    next_node[0] += 1
    lat = LAT0 + y / M_PER_DEG
    lon = LON0 + x / (M_PER_DEG * math.cos(math.radians(LAT0)))
    nodes[nid] = (lat, lon)
    node_at[key] = nid
    return nid


def way(points, **tags):
    wid = 1000 + len(ways)
    ways.append((wid, [node(x, y) for x, y in points], {k.replace("__", ":"): v for k, v in tags.items()}))
    return wid


def line(x0, y0, x1, y1, step=50.0):
    n = max(1, int(math.hypot(x1 - x0, y1 - y0) // step))
    return [(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n) for i in range(n + 1)]


def arc(cx, cy, r, a0, a1, n):
    return [(cx + r * math.cos(math.radians(a0 + (a1 - a0) * i / n)),
             cy + r * math.sin(math.radians(a0 + (a1 - a0) * i / n))) for i in range(n + 1)]


def bezier(p0, p1, p2, n=12):
    return [((1 - t) ** 2 * p0[0] + 2 * (1 - t) * t * p1[0] + t * t * p2[0],
             (1 - t) ** 2 * p0[1] + 2 * (1 - t) * t * p1[1] + t * t * p2[1]) for t in (i / n for i in range(n + 1))]


# Motorway A1. Eastbound: 2 lanes, 3 from the on-ramp merge at x=250 to x=600, then 2.
mw = dict(highway="motorway", ref="A1", maxspeed="120", surface="asphalt")
way(line(-1200, 410, 250, 410, 100), lanes="2", **mw)
way(line(250, 410, 600, 410, 50), lanes="3", **mw)
way(line(600, 410, 1200, 410, 100), lanes="2", **mw)
# Westbound, drawn east to west; the off-ramp leaves at x=-250.
way(line(1200, 430, -250, 430, 100), lanes="2", **mw)
way(line(-250, 430, -1200, 430, 100), lanes="2", **mw)

# Ramps to and from Hauptstrasse's north end (0, 350).
way(bezier((0, 350), (40, 410), (250, 410)), highway="motorway_link", oneway="yes", lanes="1",
    maxspeed="80")
# The off-ramp flies over the eastbound carriageway.
way(bezier((-250, 430), (-40, 430), (0, 350)), highway="motorway_link", lanes="1", maxspeed="80",
    bridge="yes", layer="1")

# Hauptstrasse: drawn south to north.
way(line(0, -600, 0, -300), highway="primary", name="Hauptstrasse", lanes="5", lanes__forward="3",
    lanes__backward="2", bus__lanes__forward="||designated", maxspeed="50")
way(line(0, -300, 0, 0), highway="primary", name="Hauptstrasse", lanes="5", lanes__forward="3",
    lanes__backward="2", bus__lanes__forward="||designated", maxspeed="50",
    turn__lanes__forward="left|through|through;right")
way(line(0, 0, 0, 350), highway="primary", name="Hauptstrasse", lanes="4", lanes__forward="2",
    lanes__backward="2", maxspeed="50", overtaking="no")

# Bahnhofstrasse: west to east, a crossroads at (0, 0), into the roundabout at (425, 0).
bahnhof = dict(highway="secondary", name="Bahnhofstrasse", lanes="2", width="7.5", cycleway="lane",
               maxspeed="50")
way(line(-600, 0, -300, 0), **bahnhof)
way(line(-300, 0, 0, 0), **bahnhof)
way(line(0, 0, 425, 0), **bahnhof)

# The roundabout, drawn counter-clockwise (right-hand traffic) as one closed way.
ring = arc(450, 0, 25, 180, 540, 24)
ring[-1] = ring[0]
way(ring, highway="secondary", junction="roundabout", name="Marktplatz", lanes="1", width="6")

# Arms of the roundabout.
way(line(450, 25, 450, 300), highway="tertiary", name="Bergstrasse", lanes="3", lanes__forward="2",
    lanes__backward="1", placement__forward="left_of:1", maxspeed="50")
way(line(475, 0, 900, 0), highway="tertiary", name="Seestrasse", maxspeed="50", overtaking="yes")
way(line(450, -25, 450, -200) + line(450, -200, 450, -350)[1:], highway="residential", name="Gartenweg",
    parking__lane__both="parallel", maxspeed="30")

# Schulweg: a T-junction with Hauptstrasse at (0, -300).
way(line(0, -300, -300, -300) + arc(-300, -400, 100, 90, 180, 6)[1:], highway="residential",
    name="Schulweg", maxspeed="30")
# Marktgasse: one-way south, with a contraflow cycle lane.
way(line(-300, 0, -300, -300), highway="residential", name="Marktgasse", oneway="yes",
    oneway__bicycle="no", cycleway__left="lane", maxspeed="30")
# Lindenweg with a bend, Rosenweg a living street, Am Bach a narrow residential with width in feet.
way([(-400, -400), (-500, -420), (-560, -480), (-600, -600)], highway="residential", name="Lindenweg")
way([(-300, -150), (-200, -150), (-150, -100)], highway="living_street", name="Rosenweg")
way(line(450, -200, 700, -200), highway="residential", name="Am Bach", width="16'")

# A service road (drawn only with --service) and a footpath (never drawn).
way(line(0, -450, 120, -450), highway="service", service="parking_aisle")
way(line(-310, -150, -600, -150), highway="footway")

# Paint across the road: signals at the crossroads (a stop line on each approach), a signalled
# pedestrian crossing on Bahnhofstrasse, a zebra on Hauptstrasse, a stop sign where Schulweg meets
# Hauptstrasse and a give-way sign where Seestrasse enters the roundabout.
node_tags[node(0, 0)] = {"highway": "traffic_signals"}
node_tags[node(-150, 0)] = {"highway": "traffic_signals", "crossing": "traffic_signals"}
node_tags[node(0, -150)] = {"highway": "crossing", "crossing": "zebra"}
node_tags[node(0, -300)] = {"highway": "stop"}
node_tags[node(475, 0)] = {"highway": "give_way"}

xs = [v[1] for v in nodes.values()]
ys = [v[0] for v in nodes.values()]
pad = 0.002
out = ["<?xml version='1.0' encoding='UTF-8'?>",
       "<!-- Lanemark, a sample town authored for lanemap (samples/make_town.py). CC0. -->",
       "<osm version='0.6' generator='lanemap samples/make_town.py'>",
       f"  <bounds minlat='{min(ys) - pad:.7f}' minlon='{min(xs) - pad:.7f}' "
       f"maxlat='{max(ys) + pad:.7f}' maxlon='{max(xs) + pad:.7f}'/>"]
for nid, (lat, lon) in nodes.items():
    head = (f"  <node id='{nid}' version='1' timestamp='2026-12-01T00:00:00Z' "
            f"lat='{lat:.7f}' lon='{lon:.7f}'")
    if nid not in node_tags:
        out.append(head + "/>")
        continue
    out.append(head + ">")
    out += [f"    <tag k={quoteattr(k)} v={quoteattr(v)}/>" for k, v in node_tags[nid].items()]
    out.append("  </node>")
for wid, refs, tags in ways:
    out.append(f"  <way id='{wid}' version='1' timestamp='2026-12-01T00:00:00Z'>")
    out += [f"    <nd ref='{r}'/>" for r in refs]
    out += [f"    <tag k={quoteattr(k)} v={quoteattr(v)}/>" for k, v in tags.items()]
    out.append("  </way>")
out.append("</osm>")
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "town.osm")
with open(path, "w") as f:
    f.write("\n".join(out) + "\n")
print(f"{path}: {len(nodes)} nodes, {len(ways)} ways")
