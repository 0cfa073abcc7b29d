// The raster path on a million triangles through llvmpipe, with a shadow map.
//
// Scene: a sphere shape tessellated by the raster path at level 250 (16 * 250^2 = 1e6
// triangles), one directional light casting shadows (one 2048^2 depth pass per frame), 1024x768,
// one sample per pixel. A RasterSession (raster/raster_session.hpp: the steps rasterScene runs)
// is set up once and draws several frames, timed step by step:
//   one-time  context creation, program build (GLSL compile and link), upload (tessellation,
//             vertex and index buffers, shadow-map and frame-target allocation)
//   frame 1   the first frame, which includes llvmpipe's compilation of its shader variants
//   frame     the median of the later frames: shadow pass, main pass, read-back of the layers
// Throughput is the scene's triangles per frame second, per llvmpipe thread.
//
// llvmpipe reads LP_NUM_THREADS once per process, when its screen is created with the first
// context (RasterOptions::threads sets it just before), so each thread count is measured in a
// process of its own: the benchmark starts itself once per thread count and round, alternating
// 1 and 2 threads, and prints the medians over the rounds.
//
// usage: bench_raster [frames [rounds]]   (default 6 frames per process, 3 rounds)
//        bench_raster --process THREADS FRAMES   (one process's measurement, one line)
#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_scene.hpp"
#include "geometry/shapes/sphere.hpp"
#include "raster/raster_session.hpp"
#include "raster/raster_shaders.hpp"
#include "scene/scene_textures.hpp"
#include "texture/texture_library.hpp"

namespace {

using namespace crossray;

constexpr int kWidth = 1024, kHeight = 768;

SceneDesc benchScene() {
  SceneDesc scene = bench::sunlitSphereScene(kWidth, kHeight);
  scene.settings.tessellationLevel = bench::kSphereLevel;
  ObjectDesc object;
  object.name = "sphere";
  object.shape = std::make_shared<const Sphere>(1.0);
  scene.objects.push_back(object);
  return scene;
}

// llvmpipe's rasteriser threads in this process (named llvmpipe-0, llvmpipe-1, ...).
int llvmpipeThreads() {
  int count = 0;
  DIR* tasks = opendir("/proc/self/task");
  if (!tasks) return -1;
  while (const dirent* entry = readdir(tasks)) {
    if (entry->d_name[0] == '.') continue;
    std::ifstream comm(std::string("/proc/self/task/") + entry->d_name + "/comm");
    std::string name;
    std::getline(comm, name);
    if (name.rfind("llvmpipe", 0) == 0) ++count;
  }
  closedir(tasks);
  return count;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// The fields one process prints, in order.
const char* const kFields[] = {"context",    "programs", "upload",       "frame1",
                               "shadow",     "main",     "readback",     "frame",
                               "shadow_cpu", "main_cpu", "readback_cpu", "frame_cpu"};
constexpr int kFieldCount = 12;

// CPU seconds of every thread of the process (the caller's and llvmpipe's).
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

int measureProcess(int threads, int frames) {
  const SceneDesc scene = benchScene();
  TextureLibrary library(false);
  const SceneTextures textures(scene, library);
  RasterOptions options;
  options.threads = threads;
  RasterSession session(scene, textures, options, raster_shaders::kMainFragment);
  const RasterSession::SetupSeconds& setup = session.setupSeconds();
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  std::vector<double> shadow, main, readBack, frame, shadowCpu, mainCpu, readBackCpu, frameCpu;
  double first = 0.0;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = Clock::now();
    const double c0 = processCpuSeconds();
    session.drawShadowMaps();
    session.finish();
    const auto t1 = Clock::now();
    const double c1 = processCpuSeconds();
    session.drawMain();
    session.finish();
    const auto t2 = Clock::now();
    const double c2 = processCpuSeconds();
    const Frame image = session.readBack();
    const auto t3 = Clock::now();
    const double c3 = processCpuSeconds();
    if (image.width() != kWidth) return 1;
    if (f == 0) {
      first = seconds(t0, t3);
      continue;
    }
    shadow.push_back(seconds(t0, t1));
    main.push_back(seconds(t1, t2));
    readBack.push_back(seconds(t2, t3));
    frame.push_back(seconds(t0, t3));
    shadowCpu.push_back(c1 - c0);
    mainCpu.push_back(c2 - c1);
    readBackCpu.push_back(c3 - c2);
    frameCpu.push_back(c3 - c0);
  }
  std::printf("threads %d llvmpipe_threads %d triangles %zu shadow_passes %zu", threads,
              llvmpipeThreads(), session.triangles(), session.shadowPasses());
  const double values[kFieldCount] = {
      setup.context,     setup.programs,  setup.upload,        first,
      median(shadow),    median(main),    median(readBack),    median(frame),
      median(shadowCpu), median(mainCpu), median(readBackCpu), median(frameCpu)};
  for (int k = 0; k < kFieldCount; ++k) std::printf(" %s %.6f", kFields[k], values[k]);
  std::printf(" renderer %s\n", session.renderer().c_str());
  return 0;
}

struct Measurement {
  std::map<std::string, double> value;
  std::string renderer;
};

bool runProcess(const std::string& self, int threads, int frames, Measurement& out) {
  const std::string command =
      "'" + self + "' --process " + std::to_string(threads) + " " + std::to_string(frames);
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return false;
  std::string line;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) line += buffer;
  if (pclose(pipe) != 0) return false;
  char key[64], text[256];
  const char* p = line.c_str();
  int used = 0;
  while (std::sscanf(p, "%63s %255s%n", key, text, &used) == 2) {
    if (std::string(key) == "renderer") {
      out.renderer = p + std::string(p).find("renderer") + 9;
      out.renderer.erase(out.renderer.find_last_not_of('\n') + 1);
      break;
    }
    out.value[key] = std::atof(text);
    p += used;
  }
  return out.value.count("frame") == 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--process") {
    return measureProcess(std::atoi(argv[2]), std::atoi(argv[3]));
  }
  const int frames = argc > 1 ? std::max(2, std::atoi(argv[1])) : 6;
  const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof self - 1);
  if (length <= 0) return 1;
  self[length] = '\0';

  const int threadCounts[2] = {1, 2};
  std::map<int, std::vector<Measurement>> runs;
  for (int r = 0; r < rounds; ++r) {
    for (int threads : threadCounts) {
      Measurement m;
      if (!runProcess(self, threads, frames, m)) {
        std::fprintf(stderr, "bench_raster: the %d-thread process failed\n", threads);
        return 1;
      }
      runs[threads].push_back(m);
    }
  }
  const Measurement& any = runs[1].front();
  const double triangles = any.value.at("triangles");
  const double drawn = triangles * (1.0 + any.value.at("shadow_passes"));
  std::printf(
      "bench_raster: %dx%d, %.0f triangles, 1 directional light with a 2048^2 shadow map "
      "(%.0f triangles drawn per frame), %s\n",
      kWidth, kHeight, triangles, drawn, any.renderer.c_str());
  std::printf(
      "  medians of %d processes per thread count (alternating), frame = median of %d "
      "frames after the first\n",
      rounds, frames - 1);
  std::map<int, double> frameSeconds;
  for (int threads : threadCounts) {
    std::map<std::string, double> med;
    for (const char* field : kFields) {
      std::vector<double> values;
      for (const Measurement& m : runs[threads]) values.push_back(m.value.at(field));
      med[field] = median(values);
    }
    frameSeconds[threads] = med["frame"];
    std::printf("  LP_NUM_THREADS=%d (%.0f llvmpipe threads)\n", threads,
                runs[threads].front().value.at("llvmpipe_threads"));
    std::printf(
        "    one-time: context %.1f ms, programs %.1f ms, upload %.1f ms; first frame "
        "%.1f ms\n",
        1e3 * med["context"], 1e3 * med["programs"], 1e3 * med["upload"], 1e3 * med["frame1"]);
    std::printf("    frame %.1f ms (shadow pass %.1f, main pass %.1f, read-back %.1f)\n",
                1e3 * med["frame"], 1e3 * med["shadow"], 1e3 * med["main"], 1e3 * med["readback"]);
    std::printf("    frame CPU %.1f ms over all threads (shadow %.1f, main %.1f, read-back %.1f)\n",
                1e3 * med["frame_cpu"], 1e3 * med["shadow_cpu"], 1e3 * med["main_cpu"],
                1e3 * med["readback_cpu"]);
    std::printf(
        "    wall: %.2f Mtris/s, %.2f Mtris/s per thread; CPU: %.2f Mtris per CPU second "
        "(scene triangles per frame; drawn: x%.0f)\n",
        1e-6 * triangles / med["frame"], 1e-6 * triangles / med["frame"] / threads,
        1e-6 * triangles / med["frame_cpu"], drawn / triangles);
  }
  std::printf("  speed-up 2 threads / 1 thread: %.3fx\n", frameSeconds[1] / frameSeconds[2]);
  return 0;
}
