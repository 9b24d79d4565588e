#!/usr/bin/env python3
# Damages geometry blobs of a map: a few random bytes in some rows' geom, or a coordinate made huge.
import random, sqlite3, sys, struct, shutil
src, dst, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
shutil.copy(src, dst)
rnd = random.Random(seed)
db = sqlite3.connect(dst)
# A damaged disk does not run triggers: drop them for the damage, then put them back.
triggers = db.execute("SELECT name, sql FROM sqlite_master WHERE type = 'trigger'").fetchall()
for name, _ in triggers: db.execute(f'DROP TRIGGER "{name}"')
table = rnd.choice(["markings", "roads", "junctions"])
rows = db.execute(f"SELECT rowid, geom FROM {table}").fetchall()
for rowid, g in rnd.sample(rows, min(len(rows), rnd.randint(1, 3))):
    b = bytearray(g)
    mode = rnd.randint(0, 3)
    if mode == 0:
        for _ in range(rnd.randint(1, 4)): b[rnd.randrange(len(b))] = rnd.randrange(256)
    elif mode == 1 and len(b) > 60:
        k = rnd.randrange(44, len(b) - 9); b[k:k+8] = struct.pack("<d", rnd.choice([1e308, -1e308, 1e12, float("nan"), float("inf")]))
    elif mode == 2:
        b = b[: rnd.randrange(len(b))]
    else:
        k = rnd.randrange(39, min(len(b), 48)); b[k:k+4] = struct.pack("<I", rnd.choice([0xFFFFFFFF, 0x7FFFFFFF, 100000000, 0]))
    db.execute(f"UPDATE {table} SET geom = ? WHERE rowid = ?", (bytes(b), rowid))
for _, sql in triggers: db.execute(sql)
db.commit()
