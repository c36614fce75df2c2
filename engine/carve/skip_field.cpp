#include "engine/carve/skip_field.hpp"

#include <cmath>


namespace beamgrasp {

kernels::SkipField SkipFieldImage::field() const {
  return {dist.ptr<float>(0), block, block_shift, pad, int(dist.step[0] / sizeof(float)), lipschitz_px, disc_r2};
}

SkipFieldImage make_skip_field(const cv::Mat& mask, OutsideImage outside, const kernels::ProjectionCamera& cam, int pad) {
  SkipFieldImage f;
  const int bs = f.block;
  f.pad = (pad + bs - 1) / bs * bs;
  const int off_class = outside == OutsideImage::Keep ? 1 : 0;
  const int bw = (mask.cols + 2 * f.pad + bs - 1) / bs, bh = (mask.rows + 2 * f.pad + bs - 1) / bs;
  // Block classes: bit 0 "holds background", bit 1 "holds object"; the pad (and the ragged edge
  // past the image) holds the off-image class.
  cv::Mat has(bh, bw, CV_8U, cv::Scalar(off_class ? 2 : 1));
  const int b0 = f.pad / bs;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    uint8_t* brow = has.ptr<uint8_t>(b0 + y / bs) + b0;
    if (y % bs == 0)
      for (int bx = 0; bx < (mask.cols + bs - 1) / bs; ++bx) brow[bx] = 0;
    for (int x = 0; x < mask.cols; ++x) brow[x / bs] |= row[x] ? 2 : 1;
  }
  // Blocks straddling the image's right or bottom edge also hold off-image pixels.
  if (mask.cols % bs)
    for (int by = 0; by < bh; ++by) has.at<uint8_t>(by, b0 + mask.cols / bs) |= off_class ? 2 : 1;
  if (mask.rows % bs)
    for (int bx = 0; bx < bw; ++bx) has.at<uint8_t>(b0 + mask.rows / bs, bx) |= off_class ? 2 : 1;
  // Chessboard distance in blocks to the nearest block holding the other class: for a uniform
  // block of class c, the nearest block with bit (other class) set. Two raster passes, each cell
  // from its eight neighbours, propagating within blocks of the same uniform class.
  cv::Mat k(bh, bw, CV_32S);
  const int inf = 1 << 20;
  for (int pass = 0; pass < 2; ++pass) {
    const int y0 = pass == 0 ? 0 : bh - 1, y1 = pass == 0 ? bh : -1, dy = pass == 0 ? 1 : -1;
    const int x0 = pass == 0 ? 0 : bw - 1, x1 = pass == 0 ? bw : -1, dx = pass == 0 ? 1 : -1;
    for (int y = y0; y != y1; y += dy)
      for (int x = x0; x != x1; x += dx) {
        const uint8_t h = has.at<uint8_t>(y, x);
        if (h == 3) {
          k.at<int>(y, x) = 0;  // mixed: no margin
          continue;
        }
        int best = pass == 0 ? inf : k.at<int>(y, x);
        // Neighbours already visited in this pass: the row before and the cell before.
        const int ny[4] = {y - dy, y - dy, y - dy, y};
        const int nx[4] = {x - dx, x, x + dx, x - dx};
        for (int n = 0; n < 4; ++n) {
          if (ny[n] < 0 || ny[n] >= bh || nx[n] < 0 || nx[n] >= bw) continue;
          const uint8_t hn = has.at<uint8_t>(ny[n], nx[n]);
          // A neighbour holding the other class is 1 away; one of the same uniform class passes its distance on.
          const int cand = (hn & ~h) ? 1 : hn == h ? k.at<int>(ny[n], nx[n]) + 1 : inf;
          if (cand < best) best = cand;
        }
        k.at<int>(y, x) = best;
      }
  }
  f.dist.create(bh, bw, CV_32F);
  for (int y = 0; y < bh; ++y)
    for (int x = 0; x < bw; ++x) {
      const int kk = k.at<int>(y, x);
      f.dist.at<float>(y, x) = kk <= 0 ? 0.f : float(bs * (kk - 1) + 1);
    }
  // The disc of normalised coordinates covering the padded image (generously: distortion moves
  // pixels inwards or outwards by a few percent at the corners).
  const double hx = (mask.cols / 2.0 + f.pad) / cam.fx, hy = (mask.rows / 2.0 + f.pad) / cam.fy;
  f.disc_r2 = 1.44 * (hx * hx + hy * hy);
  f.lipschitz_px = kernels::skip_lipschitz_px(cam, f.disc_r2);
  return f;
}

}  // namespace beamgrasp
