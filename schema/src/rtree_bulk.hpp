#pragma once
// Filling an SQLite R*Tree (SpatiaLite's spatial index) in one pass, for a bulk load.
//
// Inserted row by row, each entry descends the tree, splits and reinserts nodes and writes every node
// it touched back through SQL: 115 ms of generate's 230 ms of writing on Baltimore. An empty tree is
// instead packed bottom-up (Sort-Tile-Recursive: entries sorted into vertical slices by x, each slice
// by y, runs of a node's capacity made nodes, and so on up to the root) and its three shadow tables
// written directly, in the format rtree.c documents ("Database Format of R-Tree Tables"). Boxes are
// stored as rtree.c stores them (float32, the minimum rounded down and the maximum up), so queries find
// what row-by-row inserts would have found; SQLite's rtreecheck() accepts the tree.
#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lanemap::detail {

/// One entry: a row's id and its box (degrees).
struct RtreeBox {
    std::int64_t id;
    double x0, x1, y0, y1;
};

/// Puts `boxes` into the 2-dimensional R*Tree `rtree` (a virtual table of the open transaction's
/// database): packed and written directly when the tree is empty, inserted one by one otherwise.
/// Throws DatabaseError.
void rtree_fill(sqlite3* db, const std::string& rtree, std::vector<RtreeBox> boxes);

/// rtree.c's float32 of a minimum (the largest float <= v) and of a maximum (the smallest >= v).
float rtree_value_down(double v);
float rtree_value_up(double v);

} // namespace lanemap::detail
