#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "geometry/polygon.hpp"

namespace crossray {
namespace {

using Tri = std::array<std::uint32_t, 3>;

double cross2(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }

// Twice the signed area of a polygon in the xy-plane (the shoelace formula).
double shoelace(const std::vector<Vec2>& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) sum += cross2(p[i], p[(i + 1) % p.size()]);
  return sum;
}

bool insidePolygon(const std::vector<Vec2>& p, const Vec2& q) {  // even-odd crossings
  bool inside = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i].y > q.y) != (p[j].y > q.y) &&
        q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x) {
      inside = !inside;
    }
  }
  return inside;
}

bool insideTriangle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& q) {
  return cross2(b - a, q - a) > 0.0 && cross2(c - b, q - b) > 0.0 && cross2(a - c, q - c) > 0.0;
}

std::vector<Vec3> lift(const std::vector<Vec2>& p) {
  std::vector<Vec3> out;
  for (const Vec2& q : p) out.emplace_back(q.x, q.y, 0.0);
  return out;
}

// The triangles of a counter-clockwise polygon in the xy-plane tile it exactly: n - 2 of them,
// each counter-clockwise (the winding kept), their areas summing to the shoelace area, and every
// point of a fine grid (off the edges) inside exactly one triangle when inside the polygon and
// in none when outside.
void expectTiling(const std::vector<Vec2>& p, const PolygonTriangles& split) {
  EXPECT_EQ(split.problem, nullptr);
  ASSERT_EQ(split.triangles.size(), p.size() - 2);
  double area = 0.0;
  for (const Tri& t : split.triangles) {
    const double a = cross2(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
    EXPECT_GT(a, 0.0) << t[0] << " " << t[1] << " " << t[2];
    area += a;
  }
  EXPECT_NEAR(area, shoelace(p), 1e-12);
  for (int i = 0; i < 64; ++i) {
    for (int j = 0; j < 64; ++j) {
      const Vec2 q(-0.5 + (i + 0.37) * 3.5 / 64, -0.5 + (j + 0.61) * 3.5 / 64);
      int covered = 0;
      for (const Tri& t : split.triangles) covered += insideTriangle(p[t[0]], p[t[1]], p[t[2]], q);
      EXPECT_EQ(covered, insidePolygon(p, q) ? 1 : 0) << q.x << " " << q.y;
    }
  }
}

TEST(EarClipping, ConvexPentagonGivesTheFan) {
  const std::vector<Vec2> p = {{1, 0}, {2, 0.8}, {1.6, 2}, {0.4, 2}, {0, 0.8}};
  const PolygonTriangles split = triangulatePolygon(lift(p));
  expectTiling(p, split);
  EXPECT_EQ(split.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

TEST(EarClipping, ConcaveDartKeepsItsNotch) {
  // An arrowhead: the reflex corner 3 lies inside the fan's first triangle (0, 1, 2).
  const std::vector<Vec2> p = {{0, 0}, {2, 1}, {0, 2}, {0.5, 1}};
  EXPECT_DOUBLE_EQ(shoelace(p) / 2.0, 1.5);
  const PolygonTriangles split = triangulatePolygon(lift(p));
  expectTiling(p, split);
  EXPECT_EQ(split.triangles, (std::vector<Tri>{{1, 2, 3}, {0, 1, 3}}));
}

TEST(EarClipping, ConcaveLShapedHexagon) {
  // The L of area 3 starting at corner (2, 1): the fan from there would cover the missing
  // square [1, 2] x [1, 2].
  const std::vector<Vec2> p = {{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}};
  EXPECT_DOUBLE_EQ(shoelace(p) / 2.0, 3.0);
  expectTiling(p, triangulatePolygon(lift(p)));
}

TEST(EarClipping, KeepsTheWindingInAnyPlane) {
  // The dart in the xz-plane, clockwise seen from +y: its Newell normal points to -y, and every
  // triangle keeps that facing.
  const std::vector<Vec3> corners = {{0, 0, 0}, {2, 0, 1}, {0, 0, 2}, {0.5, 0, 1}};
  const PolygonTriangles split = triangulatePolygon(corners);
  EXPECT_EQ(split.problem, nullptr);
  ASSERT_EQ(split.triangles.size(), 2u);
  double area = 0.0;
  for (const Tri& t : split.triangles) {
    const Vec3 n = glm::cross(corners[t[1]] - corners[t[0]], corners[t[2]] - corners[t[0]]);
    EXPECT_LT(n.y, 0.0);
    area += glm::length(n) / 2.0;
  }
  EXPECT_DOUBLE_EQ(area, 1.5);
  EXPECT_EQ(split.triangles, (std::vector<Tri>{{1, 2, 3}, {0, 1, 3}}));
}

TEST(EarClipping, DegenerateAndNonSimplePolygonsFallBackToTheFan) {
  const std::vector<Tri> fan = {{0, 1, 2}, {0, 2, 3}};
  const PolygonTriangles line =
      triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}});
  ASSERT_NE(line.problem, nullptr);
  EXPECT_STREQ(line.problem, "is degenerate (zero area)");
  EXPECT_EQ(line.triangles, fan);
  const PolygonTriangles bowtie =
      triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 1, 0}});
  ASSERT_NE(bowtie.problem, nullptr);
  EXPECT_STREQ(bowtie.problem, "is not simple (its edges meet)");
  EXPECT_EQ(bowtie.triangles, fan);
  // A corner repeated: a zero-length edge.
  const PolygonTriangles repeated =
      triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  ASSERT_NE(repeated.problem, nullptr);
  EXPECT_EQ(repeated.triangles, fan);
}

TEST(EarClipping, TilesRandomStarShapedPolygons) {
  // Corners at increasing angles around the origin with random radii: simple, mostly concave.
  std::mt19937 random(17);
  std::uniform_real_distribution<double> radius(0.3, 1.4), jitter(0.05, 0.95);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4 + trial % 13;
    std::vector<Vec2> p;
    for (int k = 0; k < n; ++k) {
      const double a = 6.283185307179586 * (k + jitter(random)) / n;
      const double r = radius(random);
      p.emplace_back(1.25 + r * std::cos(a), 1.25 + r * std::sin(a));
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectTiling(p, triangulatePolygon(lift(p)));
  }
}

TEST(EarClipping, RandomCornersEndWithTrianglesOrAProblem) {
  // Arbitrary corners (mostly self-intersecting): n - 2 triangles of valid indices either way.
  std::mt19937 random(5);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  int problems = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Vec3> corners(std::size_t(4 + trial % 9));
    for (Vec3& c : corners) c = Vec3(coordinate(random), coordinate(random), coordinate(random));
    const PolygonTriangles split = triangulatePolygon(corners);
    ASSERT_EQ(split.triangles.size(), corners.size() - 2);
    for (const Tri& t : split.triangles) {
      for (const std::uint32_t k : t) EXPECT_LT(k, corners.size());
    }
    problems += split.problem != nullptr;
  }
  EXPECT_GT(problems, 100);
}

TEST(EarClipping, BoundsTheCornerCount) {
  std::vector<Vec3> circle;
  for (std::size_t k = 0; k <= kMaxEarClippingCorners; ++k) {
    const double a = 6.283185307179586 * double(k) / double(kMaxEarClippingCorners + 1);
    circle.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  const PolygonTriangles split = triangulatePolygon(circle);
  ASSERT_NE(split.problem, nullptr);
  EXPECT_STREQ(split.problem, "has too many corners for ear clipping");
  EXPECT_EQ(split.triangles.size(), kMaxEarClippingCorners - 1);
  circle.pop_back();  // exactly the bound: clipped (a convex polygon: the fan, without problem)
  EXPECT_EQ(triangulatePolygon(circle).problem, nullptr);
  // A comb of the largest size clipped: a bottom edge and a zigzag top of 510 corners, every
  // other one reflex.
  std::vector<Vec2> comb = {{0, 0}, {2.9, 0}};
  for (std::size_t k = 0; k + 2 < kMaxEarClippingCorners; ++k) {
    comb.emplace_back(2.9 - 2.9 * double(k) / double(kMaxEarClippingCorners - 3),
                      k % 2 == 0 ? 2.5 : 1.0);
  }
  ASSERT_EQ(comb.size(), kMaxEarClippingCorners);
  expectTiling(comb, triangulatePolygon(lift(comb)));
}

}  // namespace
}  // namespace crossray
