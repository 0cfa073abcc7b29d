#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "image/image.hpp"
#include "image/image_io.hpp"
#include "image/sha256.hpp"
#include "math/errors.hpp"
#include "output_dir.hpp"

namespace crossray {
namespace fs = std::filesystem;
namespace {

// Noise compresses badly, so the file is far larger than the size limit below.
Image noise(int size) {
  Image image(size, size);
  image.addAov(Aov::Normal);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      image.setBeauty(x, y, Vec4f(value(rng), value(rng), value(rng), 1.0f));
      image.setNormal(x, y, Vec3f(value(rng), value(rng), value(rng)));
    }
  }
  return image;
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Makes every write past `bytes` fail with EFBIG (SIGXFSZ ignored) while it lives: a real
// I/O failure in the middle of OIIO's write, as a full disk would cause.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &previous_);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previousHandler_);
  }

 private:
  rlimit previous_{};
  void (*previousHandler_)(int) = nullptr;
};

TEST(AtomicWrite, ReplacesAnExistingFileAndLeavesNoTemporary) {
  const auto dir = test::freshOutputDir("AtomicReplace");
  const std::string path = (dir / "out.exr").string();
  std::ofstream(path) << "previous contents";
  writeImage(path, noise(8));
  EXPECT_EQ(readImage(path).width(), 8);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"out.exr"});
}

TEST(AtomicWrite, FailedExrWriteKeepsTheTargetAndRemovesTheTemporary) {
  const auto dir = test::freshOutputDir("AtomicExrFailure");
  const std::string path = (dir / "render.exr").string();
  writeImage(path, noise(4));
  const std::string before = sha256File(path);
  const Image big = noise(128);  // ~400 KB of float noise
  try {
    FileSizeLimit limit(16384);
    writeImage(path, big);
    FAIL() << "the write should have failed";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": cannot write the image: ", 0), 0u) << message;
    EXPECT_GT(message.size(), path.size() + 30) << "OIIO's message is missing: " << message;
  }
  EXPECT_EQ(sha256File(path), before);
  EXPECT_EQ(entries(dir), std::vector<std::string>{"render.exr"});
}

TEST(AtomicWrite, FailedPngWriteKeepsTheTargetAndRemovesTheTemporary) {
  const auto dir = test::freshOutputDir("AtomicPngFailure");
  const std::string path = (dir / "render.png").string();
  std::ofstream(path) << "previous contents";
  const Image big = noise(256);  // ~260 KB of 8-bit noise
  {
    FileSizeLimit limit(16384);
    EXPECT_THROW(writeImage(path, big), RenderError);
  }
  std::ifstream in(path);
  std::string contents;
  std::getline(in, contents);
  EXPECT_EQ(contents, "previous contents");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"render.png"});
}

TEST(AtomicWrite, UnwritableFolderIsRefusedBeforeWriting) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
  const auto dir = test::freshOutputDir("AtomicReadOnly");
  fs::create_directory(dir / "locked");
  fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(validateOutputPath((dir / "locked" / "a.exr").string()), InputError);
  EXPECT_THROW(writeImage((dir / "locked" / "a.exr").string(), Image(1, 1)), InputError);
  fs::permissions(dir / "locked", fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(dir / "locked"));
}

}  // namespace
}  // namespace crossray
