// Unique shape names within a batch: files that share a name are told apart by the
// shortest suffix of their folders ("a/cat", "b/cat"), deterministically.
#pragma once

#include <string>
#include <vector>

#include "mesh_discovery.hpp"

namespace isopart {

// Renames entries whose names collide; returns one note per renamed group.
std::vector<std::string> make_names_unique(std::vector<IndexEntry>& entries);

}  // namespace isopart
