// Skipping lattice points whose answer is certain: the same flags as lattice_test_ref, from far
// fewer projections.
//
// Why it is exact. A lattice point's answer is the class of its nearest pixel q = round(p) (or of
// the off-image region). A skip field holds, for every block of block x block pixels of the mask
// padded with the off-image class, a lower bound d on the chessboard (L-infinity) distance from
// any of its pixels to the nearest pixel of the other class: 0 for a block holding both classes,
// else block * (k - 1) + 1 where k is the chessboard distance, in blocks, to the nearest block that
// holds the other class. For a probed point p with
// nearest pixel q, any point p' with |p' - p|_inf < b = d(q) - |p - q|_inf - 1/2 has its own
// nearest pixel r within |r - q|_inf < d(q), hence the same class. Along a beam, the normalised
// image coordinates n = (x/z, y/z) move on a straight segment, monotonically, so |n' - n| grows
// with the lattice index; the pixel displacement is at most L |n' - n| with L = max(fx, fy) times a
// bound on the distortion's Jacobian norm over the disc |n| <= R:
//   1 + 3|k1|R^2 + 5|k2|R^4 + 7|k3|R^6 + 12(|p1| + |p2|)R.
// So from a probe, the next k points take its answer when the k-th point lies in front of
// min_depth (depth is affine along the beam), within the disc (convex), and within b / L of the
// probe in n. A point whose probe has no margin is tested as the reference does.
#pragma once

#include "kernels/carve.hpp"

namespace beamgrasp::kernels {

struct SkipField {
  const float* dist;        // per block, row-major: the lower bound d above, px
  int block;                // block side, px (a power of two)
  int block_shift;          // log2(block)
  int pad;                  // pixels of off-image class around the image (a multiple of block)
  int stride;               // blocks per row
  double lipschitz_px;      // L above
  double disc_r2;           // R^2: the disc where L holds
};

// The bound L for a camera over the disc |n| <= sqrt(disc_r2).
double skip_lipschitz_px(const ProjectionCamera& cam, double disc_r2);

// lattice_test_ref's flags, probing with the field (field must belong to view's mask and
// outside_keep). Tested points are computed exactly as the reference computes them; after a probe
// without margin the next points go to `dense` (a SIMD lattice test; null: probe them one by one).
// *probes, when given, is increased by the number of points actually projected.
void lattice_test_skipping(const SilhouetteView& view, const SkipField& field, const BeamLine& beam, long first,
                           int count, unsigned char* inside, int* probes, LatticeTest dense = nullptr);

// carve_beam_with driven by lattice_test_skipping; identical results to carve_beam_ref.
int carve_beam_skipping(const SilhouetteView& view, const SkipField& field, const BeamLine& beam, IntervalList in,
                        const CarveRefine& refine, IntervalBuffer& out, LatticeTest dense = nullptr);

}  // namespace beamgrasp::kernels
