-- 006: QGIS's layer_styles table, as QGIS itself creates it in SpatiaLite and GeoPackage files, so that
-- the map's layers open styled in QGIS (markings as the paint, junction areas by review status, roads
-- as thin centrelines). Filled by the map library (write_default_layer_styles) when a map is created
-- or migrated to this version; a style a user saves from QGIS lands here too, beside ours.
CREATE TABLE layer_styles (
  id                INTEGER PRIMARY KEY AUTOINCREMENT,
  f_table_catalog   VARCHAR(256),
  f_table_schema    VARCHAR(256),
  f_table_name      VARCHAR(256),
  f_geometry_column VARCHAR(256),
  styleName         TEXT,
  styleQML          TEXT,
  styleSLD          TEXT,
  useAsDefault      BOOLEAN,
  description       TEXT,
  owner             VARCHAR(30),
  ui                TEXT,
  update_time       TIMESTAMP DEFAULT CURRENT_TIMESTAMP
);
