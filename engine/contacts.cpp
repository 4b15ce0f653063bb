// rockcut: bookkeeping of the contact lists.
#include "engine/contacts.hpp"

#include "engine/fields.hpp"

namespace rockcut {

void ContactList::resize(size_t n) {
  const size_t old = size();
  fields::resize(*this, n);
  for (size_t k = old; k < n; ++k) bond[k] = -1;
  if (bonded > n) bonded = n;
}

}  // namespace rockcut
