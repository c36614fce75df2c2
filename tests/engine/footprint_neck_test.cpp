// The footprint neck (engine/scene/footprint_neck.hpp) on drawn footprints: two broad parts joined
// by a narrow neck are cut there, holes filled first; a gear's teeth, a spoon's handle, a thick
// bar between two discs, an L and pieces apart are not.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "engine/scene/footprint_neck.hpp"

using namespace beamgrasp;

namespace {

constexpr double kCell = 2.0;  // mm, the beams' side in the scene tests
constexpr int kW = 80, kH = 60;

// The cells (of kCell mm, the grid's origin at (0, 0)) whose centres `inside` holds.
std::vector<unsigned char> drawn(const std::function<bool(double, double)>& inside) {
  std::vector<unsigned char> f(size_t(kW) * kH, 0);
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) f[size_t(j) * kW + size_t(i)] = inside((i + 0.5) * kCell, (j + 0.5) * kCell) ? 1 : 0;
  return f;
}

bool disc(double x, double y, double cx, double cy, double r) { return std::hypot(x - cx, y - cy) <= r; }

// A gear: a disc of radius `root` with `teeth` teeth reaching `tip`.
bool gear(double x, double y, double cx, double cy, double root, double tip, int teeth) {
  const double r = std::hypot(x - cx, y - cy), a = std::atan2(y - cy, x - cx);
  const double phase = std::fmod(a / (2 * std::numbers::pi) * teeth + 100.0, 1.0);
  return r <= root || (r <= tip && phase < 0.45);
}

int part_at(const NeckCut& c, double x, double y) {
  return c.part_of_cell[size_t(int(y / kCell)) * kW + size_t(int(x / kCell))];
}

}  // namespace

TEST(FootprintNeck, TwoDiscsJoinedByANarrowNeckAreCutThereEachWhole) {
  // Discs of 20 and 16 mm radius whose edges lie 2 mm apart, a 4 mm wide bridge between them.
  const auto f = drawn([](double x, double y) {
    return disc(x, y, 40, 60, 20) || disc(x, y, 78, 60, 16) || (x > 55 && x < 65 && std::abs(y - 60) < 2);
  });
  const auto cut = cut_at_necks(f, kW, kH, kCell);
  ASSERT_TRUE(cut.has_value());
  EXPECT_EQ(cut->parts, 2);
  EXPECT_LT(cut->saddle_mm, 3.0);
  EXPECT_GT(cut->lower_peak_mm, 12.0);
  const int left = part_at(*cut, 40, 60), right = part_at(*cut, 78, 60);
  EXPECT_NE(left, right);
  // Every cell of each disc (not the bridge) in its own part.
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const double x = (i + 0.5) * kCell, y = (j + 0.5) * kCell;
      if (disc(x, y, 40, 60, 19)) EXPECT_EQ(part_at(*cut, x, y), left) << x << ", " << y;
      if (disc(x, y, 78, 60, 15)) EXPECT_EQ(part_at(*cut, x, y), right) << x << ", " << y;
    }
}

TEST(FootprintNeck, ARingTouchingAGearIsCutThoughTheRingsWallIsThinnerThanTheNeck) {
  // The ring's wall is 6 mm, the tooth tip against it 4 mm: the ring's hole is filled first, so
  // the ring is one broad part.
  const auto f = drawn([](double x, double y) {
    const bool ring = disc(x, y, 40, 60, 20) && !disc(x, y, 40, 60, 14);
    return ring || gear(x, y, 81, 60, 15, 21, 12);
  });
  const auto cut = cut_at_necks(f, kW, kH, kCell);
  ASSERT_TRUE(cut.has_value());
  EXPECT_EQ(cut->parts, 2);
  EXPECT_NE(part_at(*cut, 40, 41), part_at(*cut, 81, 60));
  EXPECT_EQ(part_at(*cut, 40, 41), part_at(*cut, 40, 79));
  // The hole is no cell of the footprint.
  EXPECT_EQ(part_at(*cut, 40, 60), -1);
}

TEST(FootprintNeck, OnePartsNecksAreNotCut) {
  struct Case {
    const char* name;
    std::function<bool(double, double)> inside;
  };
  const Case cases[] = {
      {"a gear", [](double x, double y) { return gear(x, y, 80, 60, 18, 25, 14); }},
      {"a spoon: a bowl and a thin handle",
       [](double x, double y) { return disc(x, y, 40, 60, 16) || (x > 50 && x < 150 && std::abs(y - 60) < 4); }},
      {"two discs and a thick bar between",
       [](double x, double y) {
         return disc(x, y, 40, 60, 14) || disc(x, y, 110, 60, 14) || (x > 40 && x < 110 && std::abs(y - 60) < 8);
       }},
      {"an L", [](double x, double y) { return (x > 20 && x < 140 && y > 20 && y < 50) || (x > 20 && x < 50 && y < 110 && y > 20); }},
      {"a ring", [](double x, double y) { return disc(x, y, 80, 60, 25) && !disc(x, y, 80, 60, 17); }},
      {"two discs apart (pieces joined across a gap)",
       [](double x, double y) { return disc(x, y, 40, 60, 20) || disc(x, y, 84, 60, 20); }},
  };
  for (const Case& c : cases) {
    const auto cut = cut_at_necks(drawn(c.inside), kW, kH, kCell);
    EXPECT_FALSE(cut.has_value()) << c.name << ": cut in " << cut->parts << " parts at a " << 2 * cut->saddle_mm
                                  << " mm neck";
  }
}

TEST(FootprintNeck, PartsTooSmallOrTooNarrowAreNotObjects) {
  // A disc of 20 mm with a 5 mm-radius knob on a 2 mm stalk: the knob is no broad part.
  const auto knob = drawn([](double x, double y) {
    return disc(x, y, 40, 60, 20) || disc(x, y, 70, 60, 5) || (x > 58 && x < 66 && std::abs(y - 60) < 1.5);
  });
  EXPECT_FALSE(cut_at_necks(knob, kW, kH, kCell).has_value());
  NeckSettings off;
  off.enabled = false;
  const auto two = drawn([](double x, double y) {
    return disc(x, y, 40, 60, 20) || disc(x, y, 78, 60, 16) || (x > 55 && x < 65 && std::abs(y - 60) < 2);
  });
  EXPECT_FALSE(cut_at_necks(two, kW, kH, kCell, off).has_value());
}
