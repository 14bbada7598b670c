// The texture unit's test scenes (tests/systemc/texture_unit): images and frames of pairs.
//   aero_scene    opencv-doc's aero1.jpg resized (a flat square pasted in) and a copy
//                 rotated by 1° and shifted by (+3, −2) px as reference (with a flat
//                 square of its own); four frames: pairs at the corners and borders
//                 (their predicted position inside), outside pairs, flat pairs, random
//                 right and wrong pairs; an empty frame; a frame whose last pair is
//                 outside; a frame of outside pairs only.
//   bounds_scene  a 0/255 pattern beside a flat half (see below).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reference_model/texture_unit.h"

namespace uwme::test {

using Frames = std::vector<std::vector<TextureUnitInput>>;

inline cv::Mat aero(int w, int h) {
  const cv::Mat img = cv::imread(std::string(UWME_OPENCV_SAMPLES_DIR) + "/aero1.jpg", cv::IMREAD_GRAYSCALE);
  if (img.empty()) return img;
  cv::Mat small;
  cv::resize(img, small, {w, h}, 0, 0, cv::INTER_AREA);
  return small;
}

// A rotation by 1° about the centre and a shift of (+3, −2) px.
inline cv::Mat warp_matrix(const cv::Mat& img) {
  cv::Mat m = cv::getRotationMatrix2D({img.cols / 2.0f, img.rows / 2.0f}, 1.0, 1.0);
  m.at<double>(0, 2) += 3;
  m.at<double>(1, 2) -= 2;
  return m;
}

inline cv::Point map_point(const cv::Mat& m, cv::Point c, const cv::Size& size) {
  const double x = m.at<double>(0, 0) * c.x + m.at<double>(0, 1) * c.y + m.at<double>(0, 2);
  const double y = m.at<double>(1, 0) * c.x + m.at<double>(1, 1) * c.y + m.at<double>(1, 2);
  return {std::clamp(static_cast<int>(std::lround(x)), 0, size.width - 1),
          std::clamp(static_cast<int>(std::lround(y)), 0, size.height - 1)};
}

struct Scene {
  cv::Mat cur, ref;
  Frames frames;
};

// aero1 with a flat 70×70 square in both images (zero variance of both) and one in the
// reference only (zero variance of the reference point).
inline Scene aero_scene(int w, int h, int seed) {
  Scene s;
  s.cur = aero(w, h);
  if (s.cur.empty()) return s;
  const cv::Rect flat(w * 3 / 4 - 35, h * 3 / 4 - 35, 70, 70);
  s.cur(flat).setTo(128);
  const cv::Mat m = warp_matrix(s.cur);
  cv::warpAffine(s.cur, s.ref, m, s.cur.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT_101);
  const cv::Point ref_flat(w / 5, h * 3 / 4);
  s.ref(cv::Rect(ref_flat.x - 35, ref_flat.y - 35, 70, 70)).setTo(90);
  const cv::Size size = s.cur.size();
  const cv::Point inside(w / 2, h / 2);  // a predicted position that passes the window check
  auto pair = [&](cv::Point c, cv::Point predicted) {
    const cv::Point r = map_point(m, c, size);
    return TextureUnitInput{c.x, c.y, r.x, r.y, predicted};
  };
  auto own = [&](cv::Point c) { return pair(c, map_point(m, c, size)); };
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_int_distribution<int> ux(20, w - 21), uy(20, h - 21);
  // Frame 1: the four corners and the borders (computed: their prediction inside),
  // the prediction's own outside pairs, flat pairs, random pairs.
  std::vector<TextureUnitInput> f1;
  for (const cv::Point c : {cv::Point(0, 0), cv::Point(w - 1, 0), cv::Point(0, h - 1), cv::Point(w - 1, h - 1),
                            cv::Point(w / 2, 0), cv::Point(0, h / 2), cv::Point(w - 1, h / 3), cv::Point(3, 5),
                            cv::Point(w - 4, h - 4), cv::Point(w / 3, h - 2)})
    f1.push_back(pair(c, inside));
  f1.push_back(own({4, h / 2}));      // outside: its prediction within α + margin of the border
  f1.push_back(own({w / 2, h - 3}));
  f1.push_back(own({flat.x + 35, flat.y + 35}));                            // both flat
  f1.push_back({ref_flat.x + 5, ref_flat.y, ref_flat.x, ref_flat.y, inside});  // the reference flat
  for (int i = 0; i < 12; ++i) f1.push_back(own({ux(rng), uy(rng)}));
  for (int i = 0; i < 3; ++i) {  // wrong matches: a random reference point
    const cv::Point c(ux(rng), uy(rng));
    f1.push_back({c.x, c.y, ux(rng), uy(rng), inside});
  }
  s.frames.push_back(f1);
  s.frames.push_back({});  // an empty frame
  std::vector<TextureUnitInput> f3;
  for (int i = 0; i < 8; ++i) f3.push_back(own({ux(rng), uy(rng)}));
  f3.push_back(own({w - 2, 10}));  // the last pair outside
  s.frames.push_back(f3);
  s.frames.push_back({own({1, 1}), own({w - 2, h - 2})});  // nothing in the set
  return s;
}

// The left half of a 0/255 pattern, 0 beyond: `stripes` two pixels wide (255, 255, 0, 0,
// …), where L5S5 reaches the largest |F| an 8-bit image gives, 32·255 (its positive
// coefficients on 255, its negative ones on 0), or all 255, where L3L3 reaches its bound
// 16·255. The reference: the same for y < H/2, mirrored left-right below (the pattern
// right, flat left).
inline Scene bounds_scene(bool stripes) {
  Scene s;
  const int w = 420, h = 288;
  s.cur = cv::Mat::zeros(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w / 2; ++x) s.cur.at<std::uint8_t>(y, x) = (stripes && ((x >> 1) & 1)) ? 0 : 255;
  cv::flip(s.cur, s.ref, 1);
  s.cur(cv::Rect(0, 0, w, h / 2)).copyTo(s.ref(cv::Rect(0, 0, w, h / 2)));
  const cv::Point inside(w / 2, h / 2);
  s.frames.push_back({
      {100, 60, 100, 60, inside},      // in the pattern: every energy at its largest (zero variance)
      {210, 60, 210, 60, inside},      // the edge, identical: C = +1
      {210, 230, 209, 230, inside},    // the edge against its mirror: C near −1
      {208, 200, 300, 210, inside},    // the edge against the reference's pattern
      {0, 0, 0, 0, inside},            // a corner in the pattern
      {212, 287, 207, 287, inside},    // the bottom border at the edge
      {150, 140, 270, 150, inside},
  });
  return s;
}

}  // namespace uwme::test
