// The kernel variants this CPU supports, as GoogleTest parameters named by variant ("sse4_2").
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kernels/dispatch.hpp"

namespace beamgrasp::test {

inline std::vector<const kernels::KernelSet*> supported_variants() {
  const kernels::KernelSet* sets;
  const int n = kernels::supported_kernel_sets(&sets);
  std::vector<const kernels::KernelSet*> v;
  for (int i = 0; i < n; ++i) v.push_back(&sets[i]);
  return v;
}

struct VariantName {
  std::string operator()(const ::testing::TestParamInfo<const kernels::KernelSet*>& info) const {
    std::string n = info.param->name;
    for (auto& ch : n)
      if (ch == '.') ch = '_';
    return n;
  }
};

}  // namespace beamgrasp::test
