// The one exception type of the store: what() is a single line naming the database.
#pragma once

#include <stdexcept>

namespace isopart {

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace isopart
