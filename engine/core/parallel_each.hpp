// Independent per-index work (a view's silhouette, a frame's stripe) on every core, failing as the
// sequential loop would: the first failure by index is rethrown, so a bad input names the same view
// or frame whatever the thread count.
#pragma once

#include <cstddef>
#include <exception>
#include <vector>

#include <tbb/parallel_for.h>

namespace beamgrasp {

template <class Work>
void for_each_index_in_parallel(std::size_t n, Work work) {
  std::vector<std::exception_ptr> failed(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    try {
      work(i);
    } catch (...) {
      failed[i] = std::current_exception();
    }
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace beamgrasp
