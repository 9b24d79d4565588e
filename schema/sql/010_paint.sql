-- 010: a line's paint: its colour (white, or yellow where a country's rules say so: between opposite
-- directions and on the left edge of one-way roadways in North America, cycle and bus lanes in
-- Switzerland) and its width in metres (a wide line beside a bus or cycle lane). Maps made before
-- read as white lines of 0.12 m.
ALTER TABLE markings ADD COLUMN colour TEXT NOT NULL DEFAULT 'white' CHECK (colour IN ('white', 'yellow'));
ALTER TABLE markings ADD COLUMN width_m REAL NOT NULL DEFAULT 0.12 CHECK (width_m > 0 AND width_m <= 1);
