-- 004: why a junction starts as needs_fix (the finding that flagged it: its complexity score and what
-- made it, or a crowded node), for the editor's review queue. Empty for the others.
ALTER TABLE junctions ADD COLUMN review_reason TEXT NOT NULL DEFAULT '';
