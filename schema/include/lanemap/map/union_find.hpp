#pragma once
// Union-find over 0..n-1, for the generator's junction clusters and the detector's chains: the root
// of a set is its smallest member (so numbering sets by root follows their first member), path
// halving keeps find() iterative and near constant.
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace lanemap {

class UnionFind {
public:
    explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
    /// The set's root, its smallest member.
    int find(int i) {
        while (at(i) != i) i = at(i) = at(at(i));
        return i;
    }
    void unite(int a, int b) {
        a = find(a), b = find(b);
        if (a != b) at(std::max(a, b)) = std::min(a, b);
    }

private:
    int& at(int i) { return parent_[static_cast<std::size_t>(i)]; }
    std::vector<int> parent_;
};

} // namespace lanemap
