// Renders a scene file through crossray's library API (the scene loader and the tracer) and
// checks the frame against `crossray trace`'s EXR of the same scene: every beauty value must
// be the same float, bit for bit (the same code rendered it), and the image must show both
// geometry and background. Prints what it compared; exits 0 when identical, 1 on a difference, 2 on
// bad input.
#include <bit>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "math/errors.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace {

int compare(const crossray::Frame& frame, const crossray::Image& reference) {
  if (frame.width() != reference.width() || frame.height() != reference.height()) {
    std::fprintf(stderr, "size %dx%d, the reference is %dx%d\n", frame.width(), frame.height(),
                 reference.width(), reference.height());
    return 1;
  }
  long hits = 0;
  for (int y = 0; y < frame.height(); ++y) {
    for (int x = 0; x < frame.width(); ++x) {
      const crossray::Vec4f ours = frame.rgba[frame.index(x, y)];
      const crossray::Vec4f theirs = reference.beauty(x, y);
      for (int c = 0; c < 4; ++c) {
        if (std::bit_cast<std::uint32_t>(ours[c]) != std::bit_cast<std::uint32_t>(theirs[c])) {
          std::fprintf(stderr, "pixel (%d, %d) channel %d: %.9g, crossray trace wrote %.9g\n", x, y,
                       c, double(ours[c]), double(theirs[c]));
          return 1;
        }
      }
      hits += ours.a == 1.0f ? 1 : 0;
    }
  }
  const long pixels = long(frame.width()) * frame.height();
  std::printf("%dx%d pixels identical to crossray trace, %ld of them hits\n", frame.width(),
              frame.height(), hits);
  // An empty frame (or one all hits) would match an equally broken reference.
  return hits > 0 && hits < pixels ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: render_scene SCENE.yaml TRACE.exr\n");
    return 1;
  }
  try {
    const crossray::SceneDesc scene = crossray::loadScene(argv[1]);
    crossray::TraceOptions options;
    options.threads = 2;
    const crossray::TraceResult result = crossray::traceScene(scene, options);
    return compare(result.frame, crossray::readImage(argv[2]));
  } catch (const crossray::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
