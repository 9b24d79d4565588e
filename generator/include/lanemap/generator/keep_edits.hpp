#pragma once
// `lanemap generate ... --keep-edits FROM.sqlite`: the hand edits recorded in FROM's `edits` table,
// re-applied onto a freshly generated map. A marking is found again by its stable keys (OSM way id
// and line position) and, among the candidates, the one nearest the edit's "before" geometry (within
// 5 m on average): its row ids change with every generation, the keys and the place do not.
// Junction reviews are found by their OSM node ids. Edits that cannot be placed are reported.
#include <cstdint>
#include <string>
#include <vector>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

struct KeptEdits {
    int applied = 0;
    std::vector<std::string> unplaced; ///< one line per edit that found nothing to apply to
};

/// Applies `from`'s edits onto `to` (in its own transaction) and records them in `to`'s edits table.
KeptEdits apply_kept_edits(Store& to, const Store& from);

} // namespace lanemap::gen
