// The built-in glider kinds compiled for the Sailplane (catalogue.cpp has
// the Glider's and the registries).

#include <deque>
#include <tuple>

#include "soaring/study/catalogue.hpp"

namespace soaring::study {

void add_builtin_sailplane_adders(std::deque<GliderKind>& kinds) {
  [&]<class... Ks>(std::tuple<Ks...>*) {
    std::size_t i = 0;
    (add_kind_adder<Ks, Sailplane>(kinds.at(i++)), ...);
  }(static_cast<BuiltinKinds*>(nullptr));
}

}  // namespace soaring::study
