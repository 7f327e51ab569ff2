// `deltabench snapshot`, `run --snapshot-at` and `batch --snapshot-at`: the requested PNG
// files at the requested size; a clear error and exit code 2 when EGL is not available.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "bench/cli/cli.h"
#include "bench/io/errors.h"
#include "bench/io/subprocess.h"
#include "bench/montecarlo/episode_table.h"
#include "bench/render/image.h"
#include "bench/render/offscreen_renderer.h"
#include "bench/snapshot/snapshots.h"
#include "tests/test_support.h"

namespace deltabench::bench {
namespace {

namespace fs = std::filesystem;

using test::Cli;

TEST(SnapshotCliTest, WritesTheRequestedFramesAtTheRequestedSize) {
  std::string why;
  if (!render::OffscreenRenderer::Create(&why)) GTEST_SKIP() << "no EGL here: " << why;
  const fs::path dir = test::FreshDir("snapshot_cli_test", "snapshot_test");
  std::string out, err;
  ASSERT_EQ(
      Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "0.25,0.5", "--size", "320x180",
           "--camera", "side", "--set", "episode.duration=0.6", "--out", dir.string()},
          &out, &err),
      kExitOk)
      << err;
  std::vector<render::Image> frames;
  for (const char* name : {"snapshot_t000.250.png", "snapshot_t000.500.png"}) {
    const render::Image img = render::ReadPng((dir / name).string());
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 180);
    frames.push_back(img);
  }
  EXPECT_NE(frames[0].rgb, frames[1].rgb);  // two moments, two pictures
  // the two frames, the directory's lock and its manifest (bench/io/output_dir.h)
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 4);
  EXPECT_TRUE(fs::exists(dir / ".lock"));
  EXPECT_TRUE(fs::exists(dir / "manifest.json"));
}

TEST(SnapshotCliTest, BadArgumentsExitTwo) {
  std::string out, err;
  EXPECT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "99", "--out", "/tmp/x"},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--at 99: expected a time in [0, episode.duration = 20] s"), std::string::npos)
      << err;
  EXPECT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "1", "--size", "big", "--out",
                 "/tmp/x"},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--size 'big': expected WIDTHxHEIGHT"), std::string::npos) << err;
}

TEST(SnapshotCliTest, NoEglIsAClearErrorWithExitTwo) {
  setenv("DELTABENCH_EGL_DISABLE", "1", 1);
  const fs::path dir = test::FreshDir("snapshot_cli_test", "snapshot_noegl");
  std::string out, err;
  const int code =
      Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "0.1", "--out", dir.string()}, &out,
          &err);
  unsetenv("DELTABENCH_EGL_DISABLE");
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_NE(err.find("rendering unavailable"), std::string::npos) << err;
  EXPECT_NE(err.find("DELTABENCH_EGL_DISABLE"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir));  // nothing written
}

// probed in a child process, as the commands do: a GL context made in this process would not
// survive the fork of `run`'s episode process (Mesa's state is not fork-safe)
bool HaveEgl() { return ProbeRenderingInChild().empty(); }

/// Exit code and output (stdout and stderr) of a shell command.
struct Process {
  int code;
  std::string output;
};

Process Shell(const std::string& command) {
  Process p{-1, {}};
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return p;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) p.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  p.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return p;
}

/// Big-endian 32-bit integer at `at` of `bytes`.
std::uint32_t Be32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

/// Number of samples in the first 'stsz' (sample size) box of an MP4, found by walking the
/// box tree moov / trak / mdia / minf / stbl (ISO/IEC 14496-12: a box is a 32-bit size, a
/// 4-character type, then its payload; stsz's payload is version/flags, sample_size,
/// sample_count). -1 when there is none.
int Mp4SampleCount(const std::string& bytes, std::size_t begin = 0,
                   std::size_t end = std::string::npos) {
  end = std::min(end, bytes.size());
  for (std::size_t at = begin; at + 8 <= end;) {
    const std::size_t size = Be32(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    if (size < 8 || at + size > end) return -1;
    if (type == "stsz" && size >= 20) return static_cast<int>(Be32(bytes, at + 16));
    if (type == "moov" || type == "trak" || type == "mdia" || type == "minf" || type == "stbl") {
      const int n = Mp4SampleCount(bytes, at + 8, at + size);
      if (n >= 0) return n;
    }
    at += size;
  }
  return -1;
}

// the files of an output directory but its lock (bench/io/output_dir.h)
std::set<std::string> Files(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() != ".lock") names.insert(e.path().filename().string());
  }
  return names;
}

void ExpectSize(const fs::path& png, int width, int height) {
  const render::Image img = render::ReadPng(png.string());
  EXPECT_EQ(img.width, width) << png;
  EXPECT_EQ(img.height, height) << png;
}

TEST(SnapshotCliTest, SnapshotEveryWritesANumberedSequence) {
  if (!HaveEgl()) GTEST_SKIP() << "no EGL here";
  const fs::path dir = test::FreshDir("snapshot_cli_test", "snapshot_every");
  std::string out, err;
  ASSERT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--snapshot-every", "0.2", "--size",
                 "96x64", "--set", "episode.duration=0.5", "--out", dir.string()},
                &out, &err),
            kExitOk)
      << err;
  // frames at 0, 0.2 and 0.4 s
  // and the manifest that makes the directory a snapshot directory
  EXPECT_EQ(Files(dir), (std::set<std::string>{"frame_00000.png", "frame_00001.png",
                                               "frame_00002.png", "manifest.json"}));
  for (const std::string& name : Files(dir)) {
    if (name != "manifest.json") ExpectSize(dir / name, 96, 64);
  }
  EXPECT_NE(out.find("3 frames 96x64 via "), std::string::npos) << out;
}

TEST(SnapshotCliTest, SnapshotEveryRejectsAPeriodBelowOneTick) {
  std::string out, err;
  EXPECT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--snapshot-every", "1e-6", "--out",
                 "/tmp/x"},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--snapshot-every 1e-06: expected a period [s] of at least one physics tick"),
            std::string::npos)
      << err;
  EXPECT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--at", "0.1", "--video", "x.mp4",
                 "--out", "/tmp/x"},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--video needs --snapshot-every"), std::string::npos) << err;
}

TEST(SnapshotCliTest, VideoWithoutFfmpegIsAClearErrorBeforeAnythingIsWritten) {
  const fs::path dir = test::FreshDir("snapshot_cli_test", "snapshot_video");
  const fs::path empty_bin = fs::path(testing::TempDir()) / "deltabench_empty_path";
  fs::create_directories(empty_bin);
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path != nullptr ? old_path : "";
  setenv("PATH", empty_bin.c_str(), 1);  // no ffmpeg on it
  std::string out, err;
  const int code =
      Cli({"snapshot", "configs/hover_arm_payload.ini", "--snapshot-every", "0.1", "--video",
           (dir / "episode.mp4").string(), "--set", "episode.duration=0.3", "--out", dir.string()},
          &out, &err);
  setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_NE(err.find("--video: ffmpeg is not installed (apt-get install ffmpeg)"),
            std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(SnapshotCliTest, VideoIsAssembledWhenFfmpegIsInstalled) {
  if (!HaveEgl()) GTEST_SKIP() << "no EGL here";
  if (FindOnPath("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed";
  const fs::path dir = test::FreshDir("snapshot_cli_test", "snapshot_video_ok");
  std::string out, err;
  ASSERT_EQ(Cli({"snapshot", "configs/hover_arm_payload.ini", "--snapshot-every", "0.1", "--video",
                 (dir / "episode.mp4").string(), "--size", "64x48", "--set", "episode.duration=0.3",
                 "--out", dir.string()},
                &out, &err),
            kExitOk)
      << err;
  // the frames at 0, 0.1, 0.2 and 0.3 s (both ends of the episode)
  int frames = 0;
  for (const std::string& name : Files(dir)) frames += name.rfind("frame_", 0) == 0 ? 1 : 0;
  EXPECT_EQ(frames, 4);
  // an MP4 (ISO base media file): its first box is 'ftyp'; and it holds every frame as one
  // video sample, counted from the file's own sample table (stsz: the sample sizes of the
  // track) and by ffprobe decoding it
  const std::string mp4 = test::Slurp(dir / "episode.mp4");
  ASSERT_GE(mp4.size(), 12u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
  EXPECT_EQ(Mp4SampleCount(mp4), frames);
  if (FindOnPath("ffprobe").empty()) GTEST_SKIP() << "ffprobe is not installed";
  Process probe = Shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_type,nb_read_frames,width,height -of csv=p=0 '" +
      (dir / "episode.mp4").string() + "'");
  EXPECT_EQ(probe.code, 0) << probe.output;
  EXPECT_EQ(probe.output, "video,64,48," + std::to_string(frames) + "\n");
}

TEST(SnapshotCliTest, RunSnapshotAtWritesFramesIntoTheRunDirectory) {
  if (!HaveEgl()) GTEST_SKIP() << "no EGL here";
  const fs::path dir = test::FreshDir("snapshot_cli_test", "run_snapshot");
  std::string out, err;
  ASSERT_EQ(Cli({"run", "configs/hover_arm_payload.ini", "--set", "episode.duration=0.5", "--set",
                 "episode.settle_time=0.1", "--snapshot-at", "0.1,0.4", "--camera", "top", "--size",
                 "120x80", "--out", dir.string()},
                &out, &err),
            kExitOk)
      << err;
  EXPECT_EQ(Files(dir),
            (std::set<std::string>{"manifest.json", "snapshot_t000.100.png",
                                   "snapshot_t000.400.png", "summary.json", "telemetry.csv"}));
  ExpectSize(dir / "snapshot_t000.100.png", 120, 80);
  ExpectSize(dir / "snapshot_t000.400.png", 120, 80);
  EXPECT_NE(out.find("snapshots         2 frames 120x80"), std::string::npos) << out;
}

TEST(SnapshotCliTest, RunSnapshotAtBadInputExitsTwoBeforeWriting) {
  const fs::path dir = test::FreshDir("snapshot_cli_test", "run_snapshot_bad");
  std::string out, err;
  EXPECT_EQ(Cli({"run", "configs/hover_arm_payload.ini", "--snapshot-at", "0.1"}, &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--snapshot-at needs --out DIR"), std::string::npos) << err;
  EXPECT_EQ(Cli({"run", "configs/hover_arm_payload.ini", "--set", "episode.duration=0.5",
                 "--snapshot-at", "0.1,2", "--out", dir.string()},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--snapshot-at 2: expected a time in [0, episode.duration = 0.5] s"),
            std::string::npos)
      << err;
  EXPECT_EQ(Cli({"run", "configs/hover_arm_payload.ini", "--snapshot-at", "0.1", "--camera",
                 "above", "--out", dir.string()},
                &out, &err),
            kExitBadInput);
  EXPECT_NE(err.find("--camera 'above': expected chase, side, top or effector"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir));

  setenv("DELTABENCH_EGL_DISABLE", "1", 1);
  const int code =
      Cli({"run", "configs/hover_arm_payload.ini", "--snapshot-at", "0.1", "--out", dir.string()},
          &out, &err);
  unsetenv("DELTABENCH_EGL_DISABLE");
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_NE(err.find("rendering unavailable: render: EGL disabled by DELTABENCH_EGL_DISABLE"),
            std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(SnapshotCliTest, BatchSnapshotAtRendersTheFirstAndTheWorstEpisode) {
  if (!HaveEgl()) GTEST_SKIP() << "no EGL here";
  const fs::path dir = test::FreshDir("snapshot_cli_test", "batch_snapshot");
  std::string out, err;
  // master seed 3: the worst episode is not the first (checked below), so the two picks differ
  ASSERT_EQ(Cli({"batch", "configs/hover_arm_payload.ini", "--episodes=3", "--seed=3", "--jobs",
                 "2", "--quiet", "--set", "episode.duration=0.5", "--set",
                 "episode.settle_time=0.1", "--randomize", "payload.mass=uniform(0,0.4)",
                 "--snapshot-at", "0.3", "--size", "64x48", "--out", dir.string()},
                &out, &err),
            kExitOk)
      << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;  // re-runs reproduce their rows
  EXPECT_NE(out.find("episode 0 (first"), std::string::npos) << out;
  EXPECT_NE(out.find("worst base RMSE"), std::string::npos) << out;
  // the worst episode is the one with the highest base RMSE in episodes.csv
  const EpisodeTable table = ReadEpisodeTable((dir / "episodes.csv").string());
  ASSERT_EQ(table.index.size(), 3u);
  ASSERT_EQ(table.metric_names[0], "base_rmse");
  const std::vector<double>& rmse = table.metrics[0];
  const auto worst =
      static_cast<std::size_t>(std::max_element(rmse.begin(), rmse.end()) - rmse.begin());
  ASSERT_NE(table.index[worst], 0) << "worst = first: the test could not tell them apart";
  char worst_name[64];
  std::snprintf(worst_name, sizeof(worst_name), "episode%06lld_t000.300.png",
                static_cast<long long>(table.index[worst]));
  std::printf("worst base RMSE: episode %lld, %.3f mm\n",
              static_cast<long long>(table.index[worst]), rmse[worst] * 1e3);
  std::set<std::string> expected = {"episode000000_t000.300.png", worst_name};
  EXPECT_EQ(Files(dir / "snapshots"), expected) << out;
  for (const std::string& name : Files(dir / "snapshots")) {
    ExpectSize(dir / "snapshots" / name, 64, 48);
  }
}

TEST(SnapshotCliTest, BatchSnapshotAtWithoutEglExitsTwoBeforeTheBatch) {
  const fs::path dir = test::FreshDir("snapshot_cli_test", "batch_snapshot_noegl");
  setenv("DELTABENCH_EGL_DISABLE", "1", 1);
  std::string out, err;
  const int code =
      Cli({"batch", "configs/hover_arm_payload.ini", "--episodes", "2", "--quiet", "--set",
           "episode.duration=0.2", "--snapshot-at", "0.1", "--out", dir.string()},
          &out, &err);
  unsetenv("DELTABENCH_EGL_DISABLE");
  EXPECT_EQ(code, kExitBadInput);
  EXPECT_NE(err.find("--snapshot-at: rendering unavailable"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir));  // the batch did not run
}

// The binary as a user runs it, in a fresh process (the EGL context is per process), on
// a machine whose EGL is broken in two ways: a bad platform choice, and no vendor driver
// at all (libglvnd finds no ICD). Either way: what is missing, exit 2, nothing written.
TEST(SnapshotCliTest, BrokenEglInAFreshProcessIsAClearErrorWithExitTwo) {
  const fs::path dir = test::FreshDir("snapshot_cli_test", "snapshot_broken_egl");
  const std::string args =
      std::string(" snapshot configs/hover_arm_payload.ini --at 0.1 --out ") + dir.string();
  Process p = Shell("DELTABENCH_EGL_PLATFORM=invalid " DELTABENCH_BINARY + args);
  EXPECT_EQ(p.code, kExitBadInput) << p.output;
  EXPECT_NE(p.output.find("rendering unavailable: render: DELTABENCH_EGL_PLATFORM='invalid' "
                          "(expected auto, device or surfaceless)"),
            std::string::npos)
      << p.output;
  p = Shell("__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/vendor.json " DELTABENCH_BINARY + args);
  EXPECT_EQ(p.code, kExitBadInput) << p.output;
  EXPECT_NE(p.output.find("rendering unavailable: render: "), std::string::npos) << p.output;
  EXPECT_FALSE(fs::exists(dir));
  // the rest of the bench is unaffected
  p = Shell("DELTABENCH_EGL_PLATFORM=invalid " DELTABENCH_BINARY
            " run configs/hover_arm_payload.ini --set episode.duration=0.2");
  EXPECT_EQ(p.code, kExitOk) << p.output;
}

}  // namespace
}  // namespace deltabench::bench
