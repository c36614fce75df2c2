// The lattice point test of kernels/carve.hpp, W points at a time with xsimd (and, below, the
// facet join test of kernels/facet_group.hpp).
//
// Same arithmetic as the reference, operation for operation (the kernel files are built with
// -ffp-contract=off and no FMA is used), so every flag equals lattice_test_ref's. The projection is
// vectorised; the nearest-pixel lookup in the mask is a scalar gather (masks are bytes). The
// scalar reference finishes the tail (MuJoCo's pattern): lengths 0 .. 2W+1 are tested.
// Include only from files compiled for one ISA: this header pulls in nothing but xsimd and the
// kernel's own plain headers.
#pragma once

#include <xsimd/xsimd.hpp>

#include "kernels/carve.hpp"
#include "kernels/facet_group.hpp"
#include "kernels/lens_simd.hpp"

namespace beamgrasp::kernels {

// The flags of W lattice points from their rounded pixel coordinates, with the mask bytes fetched
// by a vector gather where the ISA has one. Returns false where it has none (the caller's scalar
// loop then does it). Same decisions as the reference: behind the camera (or at min_depth) 0; a
// non-finite or off-image pixel outside_keep; else the mask byte != 0. The gather reads the 8
// bytes at min(index, size - 8) and shifts the wanted byte down, so it never reads past the mask;
// indices are formed in doubles (exact: integers below 2^53) and converted by the 2^52 trick.
template <class Arch, class B, class BB>
bool gather_flags(Arch, const SilhouetteView&, const B&, const B&, const BB&, const BB&, unsigned char*) {
  return false;
}

// Internal linkage: each ISA file keeps its own copy (an inline one could be merged across them).
static inline bool mask_is_gatherable(const SilhouetteView& view, double& last_word) {
  const double size = static_cast<double>(view.camera.height - 1) * view.stride + view.camera.width;
  last_word = size - 8.0;
  return view.camera.width > 0 && view.camera.height > 0 && size >= 8.0;
}

#if defined(__AVX512F__) && defined(__AVX512DQ__)
template <class B, class BB>
bool gather_flags(xsimd::avx512bw, const SilhouetteView& view, const B& ru, const B& rv, const BB& front,
                  const BB& finite, unsigned char* out) {
  double last_word;
  if (!mask_is_gatherable(view, last_word)) return false;
  const __m512d u = ru, v = rv, zero = _mm512_setzero_pd();
  const __mmask8 fr = front, fin = finite;
  const __mmask8 in_image = _mm512_cmp_pd_mask(u, zero, _CMP_GE_OQ) &
                            _mm512_cmp_pd_mask(u, _mm512_set1_pd(view.camera.width), _CMP_LT_OQ) &
                            _mm512_cmp_pd_mask(v, zero, _CMP_GE_OQ) &
                            _mm512_cmp_pd_mask(v, _mm512_set1_pd(view.camera.height), _CMP_LT_OQ);
  const __mmask8 look = fr & fin & in_image;
  const __m512d index = _mm512_maskz_mov_pd(look, _mm512_add_pd(_mm512_mul_pd(v, _mm512_set1_pd(view.stride)), u));
  const __m512d word = _mm512_min_pd(index, _mm512_set1_pd(last_word));
  const __m512d magic = _mm512_set1_pd(4503599627370496.0);  // 2^52
  const __m512i word_i = _mm512_sub_epi64(_mm512_castpd_si512(_mm512_add_pd(word, magic)), _mm512_castpd_si512(magic));
  const __m512i shift_i =
      _mm512_sub_epi64(_mm512_castpd_si512(_mm512_add_pd(_mm512_sub_pd(index, word), magic)), _mm512_castpd_si512(magic));
  const __m512i bytes = _mm512_i64gather_epi64(word_i, static_cast<const void*>(view.mask), 1);
  const __m512i byte = _mm512_and_si512(_mm512_srlv_epi64(bytes, _mm512_slli_epi64(shift_i, 3)), _mm512_set1_epi64(0xFF));
  const __mmask8 set = _mm512_test_epi64_mask(byte, byte);
  const __mmask8 keep = view.outside_keep != 0 ? static_cast<__mmask8>(fr & ~look) : static_cast<__mmask8>(0);
  const __mmask8 result = static_cast<__mmask8>((look & set) | keep);
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), _mm512_cvtepi64_epi8(_mm512_maskz_set1_epi64(result, 1)));
  return true;
}
#endif

#if defined(__AVX2__) && defined(__FMA__)
template <class B, class BB>
bool gather_flags(xsimd::fma3<xsimd::avx2>, const SilhouetteView& view, const B& ru, const B& rv, const BB& front,
                  const BB& finite, unsigned char* out) {
  double last_word;
  if (!mask_is_gatherable(view, last_word)) return false;
  const __m256d u = ru, v = rv, zero = _mm256_setzero_pd();
  const __m256d fr = front, fin = finite;
  const __m256d in_image = _mm256_and_pd(
      _mm256_and_pd(_mm256_cmp_pd(u, zero, _CMP_GE_OQ), _mm256_cmp_pd(u, _mm256_set1_pd(view.camera.width), _CMP_LT_OQ)),
      _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_GE_OQ), _mm256_cmp_pd(v, _mm256_set1_pd(view.camera.height), _CMP_LT_OQ)));
  const __m256d look = _mm256_and_pd(_mm256_and_pd(fr, fin), in_image);
  // No fused multiply-add here: the index is an exact integer either way, but keep one rounding.
  const __m256d index = _mm256_and_pd(look, _mm256_add_pd(_mm256_mul_pd(v, _mm256_set1_pd(view.stride)), u));
  const __m256d word = _mm256_min_pd(index, _mm256_set1_pd(last_word));
  const __m256d magic = _mm256_set1_pd(4503599627370496.0);  // 2^52
  const __m256i word_i = _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(word, magic)), _mm256_castpd_si256(magic));
  const __m256i shift_i =
      _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(_mm256_sub_pd(index, word), magic)), _mm256_castpd_si256(magic));
  const __m256i bytes = _mm256_i64gather_epi64(reinterpret_cast<const long long*>(view.mask), word_i, 1);
  const __m256i byte = _mm256_and_si256(_mm256_srlv_epi64(bytes, _mm256_slli_epi64(shift_i, 3)), _mm256_set1_epi64x(0xFF));
  const __m256d unset = _mm256_castsi256_pd(_mm256_cmpeq_epi64(byte, _mm256_setzero_si256()));
  const __m256d set = _mm256_andnot_pd(unset, look);
  const __m256d keep = view.outside_keep != 0 ? _mm256_andnot_pd(look, fr) : zero;
  const int result = _mm256_movemask_pd(_mm256_or_pd(set, keep));
  for (int j = 0; j < 4; ++j) out[j] = static_cast<unsigned char>((result >> j) & 1);
  return true;
}
#endif

struct LatticeTestSimd {
  template <class Arch>
  void operator()(Arch, const SilhouetteView& view, const BeamLine& beam, long first, int count,
                  unsigned char* inside) const;
};

template <class Arch>
void LatticeTestSimd::operator()(Arch, const SilhouetteView& view, const BeamLine& beam, long first, int count,
                                 unsigned char* inside) const {
  using B = xsimd::batch<double, Arch>;
  constexpr int W = static_cast<int>(B::size);
  const ProjectionCamera& c = view.camera;
  const BeamInCamera line = beam_in_camera(c, beam);
  const B base0(line.base[0]), base1(line.base[1]), base2(line.base[2]);
  const B dir0(line.dir[0]), dir1(line.dir[1]), dir2(line.dir[2]);
  const LensSimd<B> lens(c);
  const B min_depth(view.min_depth), big(1e6), neg_big(-1e6);
  const B origin(beam.lattice_origin), step(beam.lattice_step);
  alignas(64) double lane[W], us[W], vs[W], ok[W];
  for (int k = 0; k < W; ++k) lane[k] = static_cast<double>(k);
  const B lanes = B::load_aligned(lane);
  int k = 0;
  for (; k + W <= count; k += W) {
    // s = lattice_origin + double(first + k + lane) * step, exactly as the reference forms it.
    const B index = B(static_cast<double>(first + k)) + lanes;
    const B s = origin + index * step;
    const B px = base0 + s * dir0;
    const B py = base1 + s * dir1;
    const B pz = base2 + s * dir2;
    B u, v;
    lens.to_pixel(px, py, pz, u, v);
    const auto front = pz > min_depth;
    const auto finite = (u > neg_big) && (u < big) && (v > neg_big) && (v < big);
    const B ru = xsimd::round(u), rv = xsimd::round(v);
    if (gather_flags(Arch{}, view, ru, rv, front, finite, inside + k)) continue;
    ru.store_aligned(us);
    rv.store_aligned(vs);
    xsimd::select(front, xsimd::select(finite, B(1.0), B(2.0)), B(0.0)).store_aligned(ok);
    for (int j = 0; j < W; ++j) {
      unsigned char in = 0;
      if (ok[j] == 1.0) {
        const long iu = static_cast<long>(us[j]), iv = static_cast<long>(vs[j]);
        if (iu < 0 || iv < 0 || iu >= c.width || iv >= c.height) in = view.outside_keep != 0;
        else in = view.mask[iv * static_cast<long>(view.stride) + iu] != 0;
      } else if (ok[j] == 2.0) {
        in = view.outside_keep != 0;
      }
      inside[k + j] = in;
    }
  }
  // The tail: the reference.
  if (k < count) lattice_test_ref(view, beam, first + k, count - k, inside + k);
}


struct FacetJoinSimd {
  template <class Arch>
  void operator()(Arch, const double* nx, const double* ny, const double* nz, const double* offsets, int seed,
                  int first, int count, double cos_tol, double dist_tol, unsigned char* join) const {
    using B = xsimd::batch<double, Arch>;
    constexpr int W = static_cast<int>(B::size);
    const B sx(nx[seed]), sy(ny[seed]), sz(nz[seed]), sd(offsets[seed]), ct(cos_tol), dt(dist_tol);
    alignas(64) double flag[W];
    int k = 0;
    for (; k + W <= count; k += W) {
      const int f = first + k;
      const B c = sx * B::load_unaligned(nx + f) + sy * B::load_unaligned(ny + f) + sz * B::load_unaligned(nz + f);
      const auto ok = (c >= ct) && (xsimd::abs(sd - B::load_unaligned(offsets + f)) < dt);
      xsimd::select(ok, B(1.0), B(0.0)).store_aligned(flag);
      for (int j = 0; j < W; ++j) join[k + j] = flag[j] != 0.0;
    }
    if (k < count) facet_join_ref(nx, ny, nz, offsets, seed, first + k, count - k, cos_tol, dist_tol, join + k);
  }
};

}  // namespace beamgrasp::kernels
