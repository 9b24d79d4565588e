#include "lanemap/map/credit.hpp"

#include "lanemap/map/store.hpp"

namespace lanemap {

void write_credit(const SourceCredit& c, Store& store) {
    store.set_meta("attribution", c.attribution);
    store.set_meta("license", c.license);
}

SourceCredit read_credit(const Store& store) {
    SourceCredit c = SourceCredit::osm();
    if (const auto a = store.meta("attribution")) c.attribution = *a;
    if (const auto l = store.meta("license")) c.license = *l;
    return c;
}

} // namespace lanemap
