// rockcut: operations on every array of a structure-of-arrays container, driven by its
// for_each_field() list (ParticleState, BondState, ContactList, WallContactList).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace rockcut::fields {

// Resizes every array to n; new entries are value-initialised (0).
template <class C>
void resize(C& c, size_t n) {
  c.for_each_field([n](const char*, auto& v) { v.resize(n); });
}

// Keeps the entries whose keep[k] is true, in order.
template <class C>
void compact(C& c, const std::vector<char>& keep) {
  c.for_each_field([&keep](const char*, auto& v) {
    size_t out = 0;
    for (size_t k = 0; k < v.size(); ++k)
      if (keep[k]) v[out++] = v[k];
    v.resize(out);
  });
}

// Entry k of the result is entry from[k] of the input, for every array.
template <class C>
void gather(C& c, const std::vector<uint32_t>& from) {
  c.for_each_field([&from](const char*, auto& v) {
    auto old = v;
    v.resize(from.size());
    for (size_t k = 0; k < from.size(); ++k) v[k] = old[from[k]];
  });
}

// Bytes held by every array (capacities, not sizes).
template <class C>
size_t bytes(const C& c) {
  size_t b = 0;
  c.for_each_field([&b](const char*, const auto& v) { b += v.capacity() * sizeof(v[0]); });
  return b;
}

// The name of the first array whose length differs from n, or "" when all are n.
template <class C>
std::string wrong_length(const C& c, size_t n) {
  std::string bad;
  c.for_each_field([&](const char* name, const auto& v) {
    if (bad.empty() && v.size() != n) bad = name;
  });
  return bad;
}

// The name of the first array that differs between a and b (bit for bit), or "".
template <class C>
std::string first_difference(const C& a, const C& b) {
  std::vector<std::string> names;
  a.for_each_field([&names](const char* name, const auto&) { names.push_back(name); });
  std::string bad;
  size_t k = 0;
  a.for_each_field([&](const char*, const auto& va) {
    size_t q = 0;
    b.for_each_field([&](const char*, const auto& vb) {
      if (q++ != k || !bad.empty()) return;
      using A = std::decay_t<decltype(va)>;
      using B = std::decay_t<decltype(vb)>;
      if constexpr (std::is_same_v<A, B>) {
        if (va.size() != vb.size() ||
            (!va.empty() && std::memcmp(va.data(), vb.data(), va.size() * sizeof(va[0])) != 0))
          bad = names[k];
      }
    });
    ++k;
  });
  return bad;
}

}  // namespace rockcut::fields
