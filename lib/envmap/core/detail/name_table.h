// One table per enum gives its names: the canonical name (printed, written into files and
// listed in messages) and the aliases that parse too. name / parse / the list of names are
// derived from it, so the three can never disagree.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

template <class E>
struct Named {
    E value;
    const char* name;
    const char* aliases[4] = {};
};

template <class E, size_t N>
const char* nameIn(const Named<E> (&table)[N], E value) {
    for (const auto& e : table)
        if (e.value == value) return e.name;
    return "?";
}

template <class E, size_t N>
std::optional<E> parseIn(const Named<E> (&table)[N], const std::string& text) {
    for (const auto& e : table) {
        if (text == e.name) return e.value;
        for (const char* a : e.aliases)
            if (a && text == a) return e.value;
    }
    return std::nullopt;
}

template <class E, size_t N>
std::vector<std::string> namesIn(const Named<E> (&table)[N]) {
    std::vector<std::string> v;
    for (const auto& e : table) v.push_back(e.name);
    return v;
}

}  // namespace envmap
