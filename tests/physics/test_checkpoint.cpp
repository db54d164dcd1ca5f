// A run stopped at a checkpoint and resumed ends where the uninterrupted run ends.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "io/checkpoint.hpp"
#include "run/run_scene.hpp"
#include "scene_paths.hpp"

using namespace dmhs;
namespace fs = std::filesystem;

TEST(Checkpoint, StopAndResumeReproducesUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / "dmhs_checkpoint_test";
  fs::remove_all(dir);
  const ResolvedScene rs =
      load_scene("poiseuille.toml", {"run.end_time=0.4", "reference.times=[0.1, 0.4]", "run.checkpoint_interval=0.1"});
  const RunResult straight = run_scene(rs, RunOptions{});

  RunOptions o;
  o.out_dir = dir;
  o.stop_at = 0.25;
  const RunResult first = run_scene(rs, o);
  EXPECT_EQ(first.metrics["status"], "stopped");
  const double t_stop = read_checkpoint(dir / "checkpoint.bin").time;
  EXPECT_GE(t_stop, 0.25);
  EXPECT_LT(t_stop, 0.25 + rs.derived.dt);

  o.stop_at = 1e300;
  o.resume = true;
  const RunResult resumed = run_scene(rs, o);
  ASSERT_TRUE(resumed.ok);
  EXPECT_EQ(resumed.metrics["status"], "ok");
  EXPECT_EQ(resumed.metrics["steps"], straight.metrics["steps"]);
  ASSERT_EQ(resumed.probes.rows.size(), straight.probes.rows.size());
  // After the resume the particles are re-sorted, so sums run in another order:
  // agreement to round-off, not bit for bit.
  const auto a = resumed.probes.series("centreline_velocity_m_per_s");
  const auto b = straight.probes.series("centreline_velocity_m_per_s");
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * std::abs(b.back()));
  EXPECT_NEAR(resumed.metrics["reference"]["max_profile_rel_l2"].get<double>(),
              straight.metrics["reference"]["max_profile_rel_l2"].get<double>(), 1e-8);
  EXPECT_EQ(resumed.metrics["reference"]["profiles"].size(), 2u);

  // A checkpoint of another scene is refused.
  const ResolvedScene other = load_scene("poiseuille.toml", {"run.end_time=0.5", "reference.times=[0.5]"});
  EXPECT_THROW(run_scene(other, o), std::runtime_error);
  fs::remove_all(dir);
}

// A checkpoint of another format version (or a damaged one) is refused with a message
// that says what to do, not read as garbage.
TEST(Checkpoint, OtherFormatVersionAndDamageAreRefused) {
  const fs::path dir = fs::temp_directory_path() / "dmhs_checkpoint_format_test";
  fs::remove_all(dir);
  const ResolvedScene rs = load_scene("poiseuille.toml", {"run.end_time=0.2", "reference.times=[0.2]", "run.checkpoint_interval=0.1"});
  RunOptions o;
  o.out_dir = dir;
  ASSERT_TRUE(run_scene(rs, o).ok);
  const fs::path ck = dir / "checkpoint.bin";
  const CheckpointData good = read_checkpoint(ck);
  ASSERT_GT(good.particles.wall.size(), 0u);
  ASSERT_EQ(good.particles.wall_slot.size(), good.particles.size());

  auto bytes = [&] {
    std::ifstream in(ck, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  auto write = [&](const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; };
  const std::string original = bytes();
  std::string older = original;
  older[7] = '6';
  write(dir / "older.bin", older);
  try {
    read_checkpoint(dir / "older.bin");
    FAIL() << "an older checkpoint format was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint format 6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("without --resume"), std::string::npos) << e.what();
  }
  write(dir / "cut.bin", original.substr(0, original.size() / 2));
  EXPECT_THROW(read_checkpoint(dir / "cut.bin"), std::runtime_error);
  fs::remove_all(dir);
}
