// Disjoint sets over 0 .. n-1 with path halving: which items have been joined into one group.
#pragma once

#include <numeric>
#include <vector>

namespace beamgrasp {

struct UnionFind {
  std::vector<int> parent;  // parent[i] == i at a group's root
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
    return i;
  }
  void join(int a, int b) { parent[size_t(find(a))] = find(b); }
};

}  // namespace beamgrasp
