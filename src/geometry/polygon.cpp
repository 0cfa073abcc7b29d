#include "geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace crossray {

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }

// Twice the signed area of the triangle a b c: positive when counter-clockwise.
double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross2(b - a, c - a); }

bool onSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Whether the closed segments ab and cd share a point.
bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d);
  const double o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) &&
      ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))) {
    return true;
  }
  return (o1 == 0.0 && onSegment(a, b, c)) || (o2 == 0.0 && onSegment(a, b, d)) ||
         (o3 == 0.0 && onSegment(c, d, a)) || (o4 == 0.0 && onSegment(c, d, b));
}

// A simple polygon: no two edges meet except adjacent ones at their shared corner, and no edge
// doubles back along the one before it.
bool isSimple(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = p[i], &b = p[(i + 1) % n], &c = p[(i + 2) % n];
    if (a == b) return false;
    if (orient(a, b, c) == 0.0 && glm::dot(b - a, c - b) < 0.0) return false;
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // edges n-1 and 0 are adjacent
      if (segmentsMeet(a, b, p[j], p[(j + 1) % n])) return false;
    }
  }
  return true;
}

PolygonTriangles fan(std::size_t n, const char* problem) {
  PolygonTriangles out;
  out.problem = problem;
  for (std::uint32_t k = 1; k + 1 < n; ++k) out.triangles.push_back({0, k, k + 1});
  return out;
}

}  // namespace

PolygonTriangles triangulatePolygon(std::span<const Vec3> corners) {
  const std::size_t n = corners.size();
  if (n == 3) return fan(n, nullptr);
  if (n > kMaxEarClippingCorners) return fan(n, "has too many corners for ear clipping");

  // The Newell normal (sum over the edges of (y_i - y_j)(z_i + z_j), ...): its largest
  // component names the coordinate plane the polygon projects on with the least distortion.
  Vec3 newell(0.0);
  double extent = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = corners[i];
    const Vec3& b = corners[(i + 1) % n];
    newell += Vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    const Vec3 d = glm::abs(b - corners[0]);
    extent = std::max({extent, d.x, d.y, d.z});
  }
  const Vec3 m = glm::abs(newell);
  const int axis = m.x >= m.y && m.x >= m.z ? 0 : (m.y >= m.z ? 1 : 2);
  // |newell| is twice the area: relative to the polygon's size, below rounding means no area.
  if (!(m[axis] > 1e-12 * extent * extent)) return fan(n, "is degenerate (zero area)");
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = Vec2(corners[i][u], corners[i][v]);
  if (!isSimple(p)) return fan(n, "is not simple (its edges meet)");
  // The projection keeps the winding seen from the side the Newell normal points to; sign
  // makes the polygon counter-clockwise for the tests below.
  const double sign = newell[axis] > 0.0 ? 1.0 : -1.0;

  std::vector<std::uint32_t> ring(n);
  std::iota(ring.begin(), ring.end(), 0u);
  PolygonTriangles out;
  std::size_t i = 1, misses = 0;
  while (ring.size() > 3) {
    // Every corner of the ring tried since the last cut: no ear (only when rounding defeats
    // the simplicity test). Each cut shrinks the ring, so the loop ends.
    if (misses == ring.size()) return fan(n, "has no ear to clip (nearly degenerate)");
    const std::size_t count = ring.size();
    const std::size_t prev = (i + count - 1) % count, next = (i + 1) % count;
    const Vec2 &a = p[ring[prev]], &b = p[ring[i]], &c = p[ring[next]];
    bool ear = sign * orient(a, b, c) > 0.0;  // a convex corner
    for (std::size_t k = 0; ear && k < count; ++k) {
      if (k == prev || k == i || k == next) continue;
      const Vec2& q = p[ring[k]];
      ear = !(sign * orient(a, b, q) >= 0.0 && sign * orient(b, c, q) >= 0.0 &&
              sign * orient(c, a, q) >= 0.0);
    }
    if (!ear) {
      i = next;
      ++misses;
      continue;
    }
    out.triangles.push_back({ring[prev], ring[i], ring[next]});
    ring.erase(ring.begin() + std::ptrdiff_t(i));
    if (i == ring.size()) i = 0;
    misses = 0;
  }
  out.triangles.push_back({ring[0], ring[1], ring[2]});
  return out;
}

}  // namespace crossray
