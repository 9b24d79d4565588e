-- 005: the lines' topology. A marking's successors are the markings whose first point is its last
-- (within a centimetre): a line that runs on across a way split or through a junction. Rebuilt from
-- the geometry whenever markings are written (Store::rebuild_successors: generate, import-lanelet2,
-- every editor save, and this migration's first read-write open), so it never disagrees with them.
-- The exports share the nodes it names: one connected line in JOSM, connected lanelets in Lanelet2.
CREATE TABLE marking_successors (
  marking_id   INTEGER NOT NULL REFERENCES markings (id) ON DELETE CASCADE,
  successor_id INTEGER NOT NULL REFERENCES markings (id) ON DELETE CASCADE,
  PRIMARY KEY (marking_id, successor_id)
) WITHOUT ROWID;
CREATE INDEX marking_successors_by_successor ON marking_successors (successor_id);
