// Every variant of the lit-pixel search gives exactly the reference's answer: for every row width
// from 0 to past two vectors of the widest ISA (the tails), every start, thresholds at the ends of
// their range, rows with no lit pixel, one lit pixel at each position, and a lit pixel's bytes
// shifted by one or two (the phase mask must not see them).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "kernels/dispatch.hpp"
#include "tests/kernels/variants.hpp"
#include "kernels/stripe.hpp"

using namespace beamgrasp::kernels;

namespace {

class StripeVariant : public ::testing::TestWithParam<const KernelSet*> {};

}  // namespace

TEST_P(StripeVariant, FirstLitPixelEqualsTheReferenceOnRandomRows) {
  const FirstLitPixel search = GetParam()->first_lit_pixel;
  std::mt19937 rng(11);
  for (int width = 0; width <= 2 * 64 + 5; ++width)
    for (int trial = 0; trial < 12; ++trial) {
      // Mostly dark rows with sparse red, or noise over the whole range.
      std::vector<unsigned char> row(3 * size_t(width) + 1, 0);
      std::uniform_int_distribution<int> level(0, trial % 2 ? 255 : 40), pick(0, 40);
      for (auto& b : row) b = static_cast<unsigned char>(level(rng));
      for (int x = 0; x < width; ++x)
        if (pick(rng) == 0) row[3 * size_t(x) + 2] = 250;
      for (int threshold : {1, 20, 128, 255, 0, -3})
        for (int from = -1; from <= width; ++from)
          ASSERT_EQ(search(row.data(), width, from, threshold), first_lit_pixel_ref(row.data(), width, from, threshold))
              << "width " << width << " from " << from << " threshold " << threshold;
    }
}

TEST_P(StripeVariant, OneLitPixelIsFoundWhereverItIsAndShiftedBytesAreNot) {
  const FirstLitPixel search = GetParam()->first_lit_pixel;
  const int width = 211;
  for (int x = 0; x < width; ++x) {
    std::vector<unsigned char> row(3 * width, 10);
    row[3 * size_t(x) + 2] = 200;  // R of pixel x
    EXPECT_EQ(search(row.data(), width, 0, 20), x);
    EXPECT_EQ(search(row.data(), width, x + 1, 20), width);
    // The same byte pattern one and two bytes early straddles two pixels: B = 200 is not red.
    std::vector<unsigned char> shifted(3 * width, 10);
    shifted[3 * size_t(x)] = 200;
    EXPECT_EQ(search(shifted.data(), width, 0, 20), width) << x;
    shifted.assign(3 * width, 10);
    shifted[3 * size_t(x) + 1] = 200;
    EXPECT_EQ(search(shifted.data(), width, 0, 20), width) << x;
  }
  const std::vector<unsigned char> dark(3 * width, 0);
  EXPECT_EQ(search(dark.data(), width, 0, 1), width);
}

INSTANTIATE_TEST_SUITE_P(Kernels, StripeVariant, ::testing::ValuesIn(beamgrasp::test::supported_variants()),
                         beamgrasp::test::VariantName{});
