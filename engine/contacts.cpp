// rockcut: bookkeeping of the contact lists.
#include "engine/contacts.hpp"

namespace rockcut {

void ContactList::resize(size_t n) {
  i.resize(n);
  j.resize(n);
  for (auto* v : {&fn, &fs, &fx, &fy, &ti, &tj, &kn}) v->resize(n, 0.0);
  bond.resize(n, -1);
}

}  // namespace rockcut
