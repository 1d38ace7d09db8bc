#pragma once
// Union-find over 0-based ids with path halving; the caller decides which
// root survives a union (persistence needs the elder to survive).
#include <numeric>
#include <vector>

namespace pfc {

struct DisjointSets {
  std::vector<int> parent;  // parent[i]: i's parent; roots are their own parent
  explicit DisjointSets(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
};

}  // namespace pfc
