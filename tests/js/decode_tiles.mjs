// Decodes every tile of an MBTiles dump (lines "z x y HEX" of gzipped tile data, as sqlite3 prints
// them) with the web ecosystem's own decoder (@mapbox/vector-tile, what MapLibre GL and Mapbox GL
// use), and prints per zoom the layers, feature counts, geometry types and extents as JSON.
import { readFileSync } from 'node:fs';
import { gunzipSync } from 'node:zlib';
import { createRequire } from 'node:module';
const require = createRequire(import.meta.url);
const { VectorTile } = require('@mapbox/vector-tile');
const Protobuf = require('pbf');

const out = {};
for (const line of readFileSync(process.argv[2], 'utf8').split('\n')) {
  if (!line.trim()) continue;
  const [z, x, tmsY, hex] = line.split(' ');
  const y = (1 << Number(z)) - 1 - Number(tmsY); // MBTiles rows are TMS
  const tile = new VectorTile(new Protobuf(gunzipSync(Buffer.from(hex, 'hex'))));
  const zs = (out[z] ??= { tiles: 0, layers: {} });
  zs.tiles++;
  for (const [name, layer] of Object.entries(tile.layers)) {
    const l = (zs.layers[name] ??= { features: 0, types: {}, extent: layer.extent, props: {}, outside: 0, badRings: 0 });
    for (let i = 0; i < layer.length; i++) {
      const f = layer.feature(i);
      l.features++;
      l.types[f.type] = (l.types[f.type] ?? 0) + 1;
      for (const k of Object.keys(f.properties)) l.props[k] = typeof f.properties[k];
      const geom = f.loadGeometry();
      const buffer = layer.extent / 8;
      for (const ring of geom)
        for (const p of ring) if (p.x < -buffer || p.y < -buffer || p.x > layer.extent + buffer || p.y > layer.extent + buffer) l.outside++;
      // A polygon's exterior ring: positive surveyor's area in tile coordinates (MVT 2).
      if (f.type === 3) {
        let a = 0;
        const r = geom[0];
        for (let k = 0; k < r.length - 1; k++) a += r[k].x * r[k + 1].y - r[k + 1].x * r[k].y;
        if (!(a > 0)) l.badRings++;
      }
      // GeoJSON as a web map gets it: lon/lat within the world.
      const gj = f.toGeoJSON(Number(x), y, Number(z));
      const c = JSON.stringify(gj.geometry.coordinates).match(/-?\d+\.?\d*/g).map(Number);
      for (let k = 0; k + 1 < c.length; k += 2) if (Math.abs(c[k]) > 180 || Math.abs(c[k + 1]) > 90) l.outside++;
    }
  }
}
console.log(JSON.stringify(out));
