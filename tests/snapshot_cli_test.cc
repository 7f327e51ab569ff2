// `deltabench snapshot`: the requested PNG files at the requested size; a clear error and
// exit code 2 when EGL is not available.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "bench/cli.h"
#include "bench/errors.h"
#include "bench/render/image.h"
#include "bench/render/offscreen_renderer.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

int Cli(const std::vector<std::string>& args, std::string* out, std::string* err) {
  std::ostringstream o, e;
  const int code = RunCli(args, o, e);
  *out = o.str();
  *err = e.str();
  return code;
}

TEST(SnapshotCliTest, WritesTheRequestedFramesAtTheRequestedSize) {
  std::string why;
  if (!render::OffscreenRenderer::Create(&why)) GTEST_SKIP() << "no EGL here: " << why;
  const fs::path dir = fs::path(testing::TempDir()) / "deltabench_snapshot_test";
  fs::remove_all(dir);
  std::string out, err;
  ASSERT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "0.25,0.5", "--size",
                 "320x180", "--camera", "side", "--set", "episode.duration=0.6", "--out",
                 dir.string()},
                &out, &err),
            kExitOk)
      << err;
  for (const char* name : {"snapshot_t000.250.png", "snapshot_t000.500.png"}) {
    const render::Image img = render::ReadPng((dir / name).string());
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 180);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
}

TEST(SnapshotCliTest, BadArgumentsExitTwo) {
  std::string out, err;
  EXPECT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "99", "--out", "/tmp/x"},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--at 99: expected a time in [0, episode.duration = 20] s"), std::string::npos)
      << err;
  EXPECT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "1", "--size", "big",
                 "--out", "/tmp/x"},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--size 'big': expected WIDTHxHEIGHT"), std::string::npos) << err;
}

TEST(SnapshotCliTest, NoEglIsAClearErrorWithExitTwo) {
  setenv("DELTABENCH_EGL_DISABLE", "1", 1);
  const fs::path dir = fs::path(testing::TempDir()) / "deltabench_snapshot_noegl";
  fs::remove_all(dir);
  std::string out, err;
  const int code = Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "0.1", "--out",
                        dir.string()},
                       &out, &err);
  unsetenv("DELTABENCH_EGL_DISABLE");
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_NE(err.find("rendering unavailable"), std::string::npos) << err;
  EXPECT_NE(err.find("DELTABENCH_EGL_DISABLE"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir));  // nothing written
}

}  // namespace
}  // namespace deltabench::bench
