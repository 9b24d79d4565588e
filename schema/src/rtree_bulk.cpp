#include "rtree_bulk.hpp"

#include "stmt.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace lanemap::detail {

// As rtree.c's rtreeValueDown/rtreeValueUp (RNDTOWARDS, RNDAWAY), so that a box is stored as an
// INSERT would store it.
float rtree_value_down(double v) {
    float f = static_cast<float>(v);
    if (f > v) f = static_cast<float>(v * (v < 0 ? (1.0 + 1.0 / 8388608.0) : (1.0 - 1.0 / 8388608.0)));
    return f;
}
float rtree_value_up(double v) {
    float f = static_cast<float>(v);
    if (f < v) f = static_cast<float>(v * (v < 0 ? (1.0 - 1.0 / 8388608.0) : (1.0 + 1.0 / 8388608.0)));
    return f;
}

namespace {

/// A cell as stored: an id (a row's, or a child node's number) and its box in float32.
struct Cell {
    std::int64_t id;
    std::array<float, 4> box; // xmin, xmax, ymin, ymax
    float cx() const { return box[0] + box[1]; }
    float cy() const { return box[2] + box[3]; }
};

void put16(unsigned char* p, unsigned v) { p[0] = static_cast<unsigned char>(v >> 8), p[1] = static_cast<unsigned char>(v); }
void put32(unsigned char* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (24 - 8 * i));
}
void put64(unsigned char* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (56 - 8 * i));
}

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

std::int64_t count_of(sqlite3* db, const std::string& sql) {
    Stmt s(db, sql);
    return s.step() ? s.col_int(0) : 0;
}

/// Sort-Tile-Recursive: groups of at most `capacity` cells, near in x and y, in a fixed order.
std::vector<std::vector<Cell>> pack(std::vector<Cell> cells, std::size_t capacity) {
    const std::size_t nodes = (cells.size() + capacity - 1) / capacity;
    const auto slices = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(nodes))));
    const std::size_t per_slice = slices * capacity;
    // Ties by id: the same input gives the same tree.
    std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) { return a.cx() != b.cx() ? a.cx() < b.cx() : a.id < b.id; });
    std::vector<std::vector<Cell>> out;
    out.reserve(nodes);
    for (std::size_t s = 0; s < cells.size(); s += per_slice) {
        const auto b = cells.begin() + static_cast<long>(s), e = cells.begin() + static_cast<long>(std::min(cells.size(), s + per_slice));
        std::sort(b, e, [](const Cell& a, const Cell& c) { return a.cy() != c.cy() ? a.cy() < c.cy() : a.id < c.id; });
        for (auto i = b; i < e; i += static_cast<long>(std::min<std::size_t>(capacity, static_cast<std::size_t>(e - i))))
            out.emplace_back(i, i + static_cast<long>(std::min<std::size_t>(capacity, static_cast<std::size_t>(e - i))));
    }
    return out;
}

std::array<float, 4> bounds(const std::vector<Cell>& cells) {
    std::array<float, 4> b = cells.front().box;
    for (const auto& c : cells) {
        b[0] = std::min(b[0], c.box[0]), b[1] = std::max(b[1], c.box[1]);
        b[2] = std::min(b[2], c.box[2]), b[3] = std::max(b[3], c.box[3]);
    }
    return b;
}

} // namespace

void rtree_fill(sqlite3* db, const std::string& rtree, std::vector<RtreeBox> boxes) {
    if (boxes.empty()) return;
    const bool empty = count_of(db, "SELECT count(*) FROM " + quoted(rtree + "_rowid")) == 0;
    if (!empty) {
        Stmt ins(db, "INSERT INTO " + quoted(rtree) + " VALUES (?,?,?,?,?)");
        for (const auto& b : boxes) ins.bind(1, b.id).bind(2, b.x0).bind(3, b.x1).bind(4, b.y0).bind(5, b.y1).run();
        return;
    }
    // The node size is the root's (rtree.c reads it so); 8 bytes of id and 4 coordinates of 4 bytes a cell.
    const std::int64_t node_size = count_of(db, "SELECT length(data) FROM " + quoted(rtree + "_node") + " WHERE nodeno = 1");
    constexpr std::size_t kCellBytes = 8 + 4 * 4;
    if (node_size < static_cast<std::int64_t>(4 + 2 * kCellBytes)) throw DatabaseError("R*Tree " + rtree + " has no root node of a usable size");
    const std::size_t capacity = (static_cast<std::size_t>(node_size) - 4) / kCellBytes;

    std::vector<Cell> level;
    level.reserve(boxes.size());
    for (const auto& b : boxes) {
        // As rtree.c refuses it: a box whose minimum exceeds its maximum.
        if (!(b.x0 <= b.x1 && b.y0 <= b.y1)) throw DatabaseError("R*Tree " + rtree + ": the box of row " + std::to_string(b.id) + " is empty");
        level.push_back({b.id, {rtree_value_down(b.x0), rtree_value_up(b.x1), rtree_value_down(b.y0), rtree_value_up(b.y1)}});
    }
    std::vector<RtreeBox>().swap(boxes);

    Stmt node(db, "INSERT OR REPLACE INTO " + quoted(rtree + "_node") + " (nodeno, data) VALUES (?, ?)");
    Stmt parent(db, "INSERT INTO " + quoted(rtree + "_parent") + " (nodeno, parentnode) VALUES (?, ?)");
    Stmt rowid(db, "INSERT INTO " + quoted(rtree + "_rowid") + " (rowid, nodeno) VALUES (?, ?)");
    std::string blob(static_cast<std::size_t>(node_size), '\0');
    auto write_node = [&](std::int64_t no, const std::vector<Cell>& cells, int depth) {
        std::fill(blob.begin(), blob.end(), '\0');
        auto* p = reinterpret_cast<unsigned char*>(blob.data());
        if (no == 1) put16(p, static_cast<unsigned>(depth)); // the tree's depth, in the root only
        put16(p + 2, static_cast<unsigned>(cells.size()));
        unsigned char* c = p + 4;
        for (const auto& cell : cells) {
            put64(c, static_cast<std::uint64_t>(cell.id));
            for (int k = 0; k < 4; ++k) {
                std::uint32_t bits;
                std::memcpy(&bits, &cell.box[static_cast<std::size_t>(k)], 4);
                put32(c + 8 + 4 * k, bits);
            }
            c += kCellBytes;
        }
        node.bind(1, no).bind_blob(2, blob).run();
    };

    // Bottom-up: the leaves hold the rows, each level above one cell per node below; node 1 is the root.
    std::int64_t next_no = 2;
    int depth = 0;
    bool leaves = true;
    while (true) {
        if (level.size() <= capacity) {
            write_node(1, level, depth);
            for (const auto& c : level) (leaves ? rowid : parent).bind(1, c.id).bind(2, std::int64_t{1}).run();
            return;
        }
        std::vector<Cell> up;
        for (const auto& group : pack(std::move(level), capacity)) {
            const std::int64_t no = next_no++;
            write_node(no, group, 0);
            for (const auto& c : group) (leaves ? rowid : parent).bind(1, c.id).bind(2, no).run();
            up.push_back({no, bounds(group)});
        }
        level = std::move(up);
        leaves = false;
        ++depth;
    }
}

} // namespace lanemap::detail
