#pragma once
// Reading a shake strip's pictures back in tests (sim::ContactSheet's layout for pictures
// narrower than 400 px: 8 px gaps).

#include "sim/image.h"

namespace graspsim::planner {

// Picture k of a strip of w x h pictures (sim::ContactSheet's layout: 8 px gaps at this size).
inline sim::Image Picture(const sim::Image& strip, int k, int w, int h) {
  sim::Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.set(x, y, strip.at(8 + k * (w + 8) + x, 8 + y));
  return out;
}

inline int DifferingPixels(const sim::Image& a, const sim::Image& b) {
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) n += !(a.at(x, y) == b.at(x, y));
  return n;
}

}  // namespace graspsim::planner
