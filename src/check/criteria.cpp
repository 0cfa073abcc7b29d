#include "check/criteria.hpp"

#include <algorithm>
#include <cmath>

#include "raster/shadow_filter.hpp"
#include "scene/camera.hpp"

namespace crossray {

namespace {

double maxChannelDifference(const Vec4f& a, const Vec4f& b) {
  return std::max(
      {std::fabs(double(a.x) - b.x), std::fabs(double(a.y) - b.y), std::fabs(double(a.z) - b.z)});
}

// The largest difference of each channel of pixel (x, y) to its 4 neighbours (clipped at the
// border).
Vec3 localDetail(const Frame& f, int x, int y) {
  const int width = f.width(), height = f.height();
  const Vec4f& c = f.rgba[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  Vec3 detail(0.0);
  const int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& o : offsets) {
    const int nx = x + o[0], ny = y + o[1];
    if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
    const Vec4f& n = f.rgba[std::size_t(ny) * std::size_t(width) + std::size_t(nx)];
    detail = glm::max(detail, glm::abs(Vec3(n) - Vec3(c)));
  }
  return detail;
}

}  // namespace

std::vector<bool> silhouetteMask(const Frame& a, const Frame& b) {
  const int width = a.width(), height = a.height();
  std::vector<bool> mask(a.objectId.size(), false);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy) {
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const std::size_t j = std::size_t(ny) * std::size_t(width) + std::size_t(nx);
          edge = a.objectId[j] != a.objectId[i] || b.objectId[j] != b.objectId[i];
        }
      }
      mask[i] = edge;
    }
  }
  return mask;
}

double meanValue(const Frame& frame) {
  double sum = 0.0;
  for (const Vec4f& c : frame.rgba) sum += double(c.x) + c.y + c.z;
  return frame.rgba.empty() ? 0.0 : sum / (3.0 * double(frame.rgba.size()));
}

namespace {

// Whether the tessellation's vertex normals differ: a flat shape (a disk) refines only its
// outline, which lies on silhouettes, so its compared pixels do not change with the level.
bool hasCurvedSurface(const TriangleMesh& mesh) {
  return std::any_of(mesh.normals.begin(), mesh.normals.end(),
                     [&](const Vec3& n) { return n != mesh.normals.front(); });
}

// Whether the material's shading ignores the surface: Blinn-Phong or Phong with D = S = 0
// leaves the emission E (7.22) and an ambient term A D = 0 (7.6).
bool shadingIgnoresSurface(const MaterialDesc& m) {
  const bool phong = m.model == BrdfModel::BlinnPhong || m.model == BrdfModel::Phong;
  return phong && m.diffuse == Color(0.0) && m.specular == Color(0.0);
}

}  // namespace

std::vector<bool> curvedObjects(const SceneDesc& scene, bool textured) {
  std::vector<bool> curved(scene.objects.size() + 1, false);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectDesc& o = scene.objects[i];
    const ShapePtr& shape = o.shape;
    const MaterialDesc& material = scene.materials[o.material];
    if (!shape || material.hasMaps() != textured || shadingIgnoresSurface(material)) continue;
    const TriangleMesh coarse = shape->tessellate(4);
    curved[i + 1] =
        shape->tessellate(2).triangleCount() != coarse.triangleCount() && hasCurvedSurface(coarse);
  }
  return curved;
}

std::vector<int> shadowEdgeRadius(const SceneDesc& scene, const Frame& trace,
                                  const std::vector<double>& texelWidth) {
  const int width = trace.width(), height = trace.height();
  const Camera camera(scene.camera, width, height);
  const Mat4 m = camera.projectionMatrix() * camera.viewMatrix();
  const auto row = [&](int r) { return Vec3(m[0][r], m[1][r], m[2][r]); };
  const int largest = std::max(width, height);
  std::vector<int> radius(trace.rgba.size(), 0);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
      if (trace.objectId[i] == 0 || !std::isfinite(trace.depth[i])) continue;
      const Ray ray = camera.generateRay(x + 0.5, y + 0.5);
      const Vec3 p = ray.origin + double(trace.depth[i]) * glm::normalize(ray.direction);
      // |J|: pixel = ((ndc.x + 1) w / 2, (1 - ndc.y) h / 2), ndc = clip.xy / clip.w.
      const Vec4 clip = m * Vec4(p, 1.0);
      const Vec3 dx = (row(0) - (clip.x / clip.w) * row(3)) * (0.5 * width / clip.w);
      const Vec3 dy = (row(1) - (clip.y / clip.w) * row(3)) * (0.5 * height / clip.w);
      const double jacobian = std::sqrt(glm::dot(dx, dx) + glm::dot(dy, dy));
      const Vec3 n = glm::normalize(Vec3(trace.normal[i]));
      double rho = 0.0;
      for (std::size_t l = 0; l < scene.lights.size() && l < texelWidth.size(); ++l) {
        const LightDesc& light = scene.lights[l];
        const bool directional = light.type == LightType::Directional;
        const Vec3 toLight = directional ? -light.direction : light.position - p;
        const double cosine = glm::dot(n, glm::normalize(toLight));
        if (cosine <= 0.0 || texelWidth[l] <= 0.0) continue;
        const double tau = directional ? texelWidth[l] : texelWidth[l] * glm::length(toLight);
        rho = std::max(rho, kShadowPenumbraTexels * tau * jacobian / cosine);
      }
      radius[i] = int(std::clamp(std::ceil(rho), 1.0, double(largest)));
    }
  }
  return radius;
}

std::vector<Vec3> shadowEdgeAllowance(const Frame& shadowed, const Frame& unshadowed,
                                      const std::vector<int>& radius) {
  const int width = shadowed.width(), height = shadowed.height();
  std::vector<Vec3> taken(shadowed.rgba.size());
  for (std::size_t i = 0; i < taken.size(); ++i) {
    taken[i] = Vec3(unshadowed.rgba[i]) - Vec3(shadowed.rgba[i]);
  }
  std::vector<Vec3> allowance(taken.size(), Vec3(0.0));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
      const int r = radius[i];
      if (r == 0) continue;
      Vec3 lo(kInfinity), hi(-kInfinity);
      for (int ny = std::max(y - r, 0); ny <= std::min(y + r, height - 1); ++ny) {
        for (int nx = std::max(x - r, 0); nx <= std::min(x + r, width - 1); ++nx) {
          const Vec3& v = taken[std::size_t(ny) * std::size_t(width) + std::size_t(nx)];
          lo = glm::min(lo, v);
          hi = glm::max(hi, v);
        }
      }
      allowance[i] = hi - lo;
    }
  }
  return allowance;
}

Frame boxDownsample(const Frame& fine, int k) {
  const int width = fine.width() / k, height = fine.height() / k;
  Frame frame(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      Vec4 sum(0.0);
      const std::uint32_t first = fine.objectId[fine.index(x * k, y * k)];
      std::uint32_t id = first;
      for (int sy = 0; sy < k; ++sy) {
        for (int sx = 0; sx < k; ++sx) {
          const std::size_t j = fine.index(x * k + sx, y * k + sy);
          sum += Vec4(fine.rgba[j]);
          if (fine.objectId[j] != first) id = kMixedObjectId;
        }
      }
      const std::size_t i = frame.index(x, y);
      frame.rgba[i] = Vec4f(sum / double(k * k));
      frame.objectId[i] = id;
    }
  }
  return frame;
}

Stage1Result compareStage1(const Frame& t, const Frame& r, bool textured,
                           const std::vector<bool>& curved,
                           const std::vector<Vec3>& shadowAllowance) {
  Stage1Result s;
  s.textured = textured;
  s.shadows = !shadowAllowance.empty();
  s.pixels = t.rgba.size();
  s.imageMean = meanValue(t);
  const std::size_t width = std::size_t(t.width());
  const std::vector<bool> silhouette = silhouetteMask(t, r);
  double sumAll = 0.0, sum = 0.0, sumDifference = 0.0, sumCurved = 0.0;
  std::uint64_t curvedPixels = 0;
  for (std::size_t i = 0; i < t.rgba.size(); ++i) {
    const Vec4f &a = t.rgba[i], &b = r.rgba[i];
    if (!std::isfinite(a.x + a.y + a.z) || !std::isfinite(b.x + b.y + b.z)) {
      ++s.nonFinite;
      continue;
    }
    Vec3 allowed =
        textured ? kTextureDetail * localDetail(t, int(i % width), int(i / width)) : Vec3(0.0);
    if (s.shadows) {
      allowed += shadowAllowance[i];
      if (shadowAllowance[i] != Vec3(0.0)) ++s.shadowEdgePixels;
    }
    const Vec3 difference = glm::abs(Vec3(a) - Vec3(b));
    const Vec3 excess = glm::max(difference - allowed, Vec3(0.0));
    const double e = excess.x + excess.y + excess.z;
    sumDifference += difference.x + difference.y + difference.z;
    const std::uint32_t id = t.objectId[i];
    if (!silhouette[i] && id == r.objectId[i] && id < curved.size() && curved[id]) {
      // Stage 2 compares without shadows: its floor leaves the shadow edges out.
      const Vec3 unshadowed =
          s.shadows ? glm::max(difference - shadowAllowance[i], Vec3(0.0)) : difference;
      sumCurved += unshadowed.x + unshadowed.y + unshadowed.z;
      ++curvedPixels;
    }
    const double d = std::max({excess.x, excess.y, excess.z});
    sumAll += e;
    if (silhouette[i]) {
      ++s.silhouettePixels;
      if (d > kStage1PixelTolerance) ++s.silhouetteOver;
      continue;
    }
    ++s.interiorPixels;
    sum += e;
    if (d <= kStage1PixelTolerance) ++s.withinPixels;
    if (d > s.interiorMaxAbs) {
      s.interiorMaxAbs = d;
      s.maxX = int(i % width);
      s.maxY = int(i / width);
    }
  }
  const auto relative = [&](double m) {
    return s.imageMean > 0.0 ? m / s.imageMean : (m > 0.0 ? kInfinity : 0.0);
  };
  s.meanAbs = s.interiorPixels ? sum / (3.0 * double(s.interiorPixels)) : 0.0;
  s.meanRelative = relative(s.meanAbs);
  s.meanAbsAll = s.pixels ? sumAll / (3.0 * double(s.pixels)) : 0.0;
  s.meanDifferenceAll = s.pixels ? sumDifference / (3.0 * double(s.pixels)) : 0.0;
  s.meanDifferenceCurved = curvedPixels ? sumCurved / (3.0 * double(curvedPixels)) : 0.0;
  s.meanRelativeAll = relative(s.meanAbsAll);
  s.withinPercent =
      s.interiorPixels ? 100.0 * double(s.withinPixels) / double(s.interiorPixels) : 100.0;
  s.meanOk = s.meanRelative < kStage1MeanRelative;
  s.pixelsOk = s.withinPercent >= kStage1WithinPercent;
  s.pass = s.meanOk && s.pixelsOk && s.nonFinite == 0;
  return s;
}

Stage2Level compareStage2Level(const Frame& t, const Frame& r, const std::vector<bool>& curved,
                               std::uint64_t& nonFinite, std::vector<Stage2Level>* byObject) {
  Stage2Level row;
  const std::vector<bool> silhouette = silhouetteMask(t, r);
  double sum = 0.0;
  std::vector<double> objectSums(byObject ? curved.size() : 0, 0.0);
  if (byObject) byObject->assign(curved.size(), Stage2Level{});
  for (std::size_t i = 0; i < t.rgba.size(); ++i) {
    const std::uint32_t id = t.objectId[i];
    if (silhouette[i] || id != r.objectId[i] || id >= curved.size() || !curved[id]) continue;
    const Vec4f &a = t.rgba[i], &b = r.rgba[i];
    if (!std::isfinite(a.x + a.y + a.z) || !std::isfinite(b.x + b.y + b.z)) {
      ++nonFinite;
      continue;
    }
    const double e =
        std::fabs(double(a.x) - b.x) + std::fabs(double(a.y) - b.y) + std::fabs(double(a.z) - b.z);
    const double m = maxChannelDifference(a, b);
    ++row.pixels;
    sum += e;
    row.maxAbs = std::max(row.maxAbs, m);
    if (byObject) {
      Stage2Level& own = (*byObject)[id];
      ++own.pixels;
      objectSums[id] += e;
      own.maxAbs = std::max(own.maxAbs, m);
    }
  }
  row.meanAbs = row.pixels ? sum / (3.0 * double(row.pixels)) : 0.0;
  for (std::size_t id = 0; id < objectSums.size(); ++id) {
    Stage2Level& own = (*byObject)[id];
    own.meanAbs = own.pixels ? objectSums[id] / (3.0 * double(own.pixels)) : 0.0;
  }
  return row;
}

int judgeStage2Series(std::vector<Stage2Level>& levels, double floor, int finestSteps) {
  int judged = 0;
  for (std::size_t i = 1; i < levels.size(); ++i) {
    Stage2Level& row = levels[i];
    const Stage2Level& previous = levels[i - 1];
    row.ratio = row.meanAbs > 0.0 ? previous.meanAbs / row.meanAbs : kInfinity;
    row.judged = previous.meanAbs > floor;
    row.pass = !row.judged || row.ratio >= kStage2MinFall;
    if (row.judged) ++judged;
  }
  // The finest judged steps must show the asymptotic rate (their geometric mean).
  std::vector<Stage2Level*> finest;
  for (auto row = levels.rbegin(); row != levels.rend() && int(finest.size()) < finestSteps;
       ++row) {
    if (row->judged) finest.push_back(&*row);
  }
  if (finest.empty()) return judged;
  double product = 1.0;
  for (const Stage2Level* row : finest) product *= row->ratio;
  if (std::pow(product, 1.0 / double(finest.size())) < kStage2MinRatio)
    finest.front()->pass = false;
  return judged;
}

namespace {

bool seriesPasses(const std::vector<Stage2Level>& levels) {
  return std::all_of(levels.begin(), levels.end(), [](const Stage2Level& row) { return row.pass; });
}

}  // namespace

namespace {

// Why an object was not judged or failed: names the level and the numbers that decided it.
void judgeObject(Stage2Object& object, double floor) {
  const Stage2Level* fewest = nullptr;
  for (const Stage2Level& row : object.levels) {
    if (!fewest || row.pixels < fewest->pixels) fewest = &row;
  }
  object.fewestPixels = fewest ? fewest->pixels : 0;
  object.judgeable = object.fewestPixels >= kStage2MinObjectPixels;
  object.judgedSteps = judgeStage2Series(object.levels, floor, kStage2ObjectFinestSteps);
  object.reason.clear();
  if (!object.judgeable) {
    object.verdict = Stage2Verdict::NotJudged;
    object.reason = std::to_string(object.fewestPixels) + " compared pixels at level " +
                    std::to_string(fewest ? fewest->level : 0) + ", fewer than " +
                    std::to_string(kStage2MinObjectPixels) + " (a larger image helps)";
  } else if (object.judgedSteps < kStage2MinJudgedSteps) {
    object.verdict = Stage2Verdict::Failure;
    // The first level whose error is at the floor: no step from it on is judged.
    int atFloor = 0;
    for (const Stage2Level& row : object.levels) {
      if (row.meanAbs <= floor) {
        atFloor = row.level;
        break;
      }
    }
    object.reason = "too few judged steps: " + std::to_string(object.judgedSteps) + " of " +
                    std::to_string(kStage2MinJudgedSteps) +
                    ", its error is at the floor from level " + std::to_string(atFloor) +
                    " (finer steps start at the floor)";
  } else if (!seriesPasses(object.levels)) {
    object.verdict = Stage2Verdict::Failure;
    object.reason = "too slow";
  } else {
    object.verdict = Stage2Verdict::Pass;
  }
  object.pass = object.verdict != Stage2Verdict::Failure;
}

}  // namespace

void judgeStage2(Stage2Result& stage2) {
  judgeStage2Series(stage2.levels, stage2.floor, 1);
  bool failed = stage2.nonFinite != 0 || !seriesPasses(stage2.levels);
  stage2.judgedAnObject = false;
  stage2.judgedObjects = stage2.notJudgedObjects = 0;
  for (Stage2Object& object : stage2.objects) {
    judgeObject(object, stage2.floor);
    stage2.judgedAnObject = stage2.judgedAnObject || object.judgeable;
    if (object.judgeable) ++stage2.judgedObjects;
    if (object.verdict == Stage2Verdict::NotJudged) ++stage2.notJudgedObjects;
    failed = failed || object.verdict == Stage2Verdict::Failure;
  }
  stage2.verdict = failed ? Stage2Verdict::Failure
                   : stage2.notJudgedObjects > 0 || !stage2.judgedAnObject
                       ? Stage2Verdict::NotJudged
                       : Stage2Verdict::Pass;
  stage2.pass = stage2.verdict == Stage2Verdict::Pass;
}

}  // namespace crossray
