#pragma once
// Removing repeated kernels: a list of pairs is a repeat of an earlier one
// when both hold the same members in any order. Used where the kernel stage
// collects its proposals (matching/kernel.cpp) and where the completion
// chooses among them (matching/selection.cpp).
#include <algorithm>
#include <utility>
#include <vector>

namespace pfc {

// The member lists seen so far, each kept sorted.
template <class Item>
class DistinctSets {
 public:
  // True, and `members` remembered, when no list with the same members (in
  // any order) was inserted before; false otherwise.
  bool insert(std::vector<Item> members) {
    std::sort(members.begin(), members.end());
    if (std::find(seen_.begin(), seen_.end(), members) != seen_.end()) return false;
    seen_.push_back(std::move(members));
    return true;
  }

 private:
  std::vector<std::vector<Item>> seen_;
};

}  // namespace pfc
