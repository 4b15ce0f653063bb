// rockcut: the specimen file read back is checked field by field, and a cache stands in for
// a generation only when it is this recipe's (issue 21, item 3); the size estimate made
// before building, against the packing built (item 4).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "setup/specimen.hpp"

using namespace rockcut;

namespace {

SpecimenSpec small_spec() {
  SpecimenSpec s;
  s.width = 0.012;
  s.height = 0.012;
  return s;
}

const Specimen& shared() {
  static const Specimen s = make_specimen(small_spec(), 5);
  return s;
}

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "rockcut_spfile_" + std::to_string(getpid()) + "_" + name;
}

void spit(const std::string& p, const std::string& t) { std::ofstream(p, std::ios::binary) << t; }

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The refusal of a specimen file's text; fails the test when it loads.
std::string refusal(const std::string& text) {
  try {
    parse_specimen(text, "cache.txt");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text.substr(0, 800);
  return "";
}

void expect_has(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

// A file written (with valid hashes) from the shared specimen after craft.
std::string crafted(const std::function<void(Specimen&)>& craft) {
  Specimen s = shared();
  craft(s);
  return specimen_text(s);
}

}  // namespace

TEST(SpecimenFile, RoundTripIsExact) {
  const Specimen t = parse_specimen(specimen_text(shared()), "x.txt");
  EXPECT_EQ(t.x, shared().x);
  EXPECT_EQ(t.r, shared().r);
  EXPECT_EQ(t.recipe_hash, specimen_recipe_hash(shared().spec, 5));
}

TEST(SpecimenFile, DamagedFilesAreRefusedWithTheLineOrField) {
  const std::string good = specimen_text(shared());
  // Truncated in its last line, and one disc line short of the header.
  expect_has(refusal(good.substr(0, good.size() - 30)), {"cache.txt", "end"});
  const size_t last = good.rfind('\n', good.rfind("\nend ") - 1);
  expect_has(refusal(good.substr(0, last + 1) + good.substr(good.rfind("end "))),
             {"cache.txt", "end"});
  // A count the file cannot hold is refused before anything is allocated.
  std::string big = good;
  big.replace(big.find("\ndiscs ") + 7,
              big.find('\n', big.find("\ndiscs ") + 1) - big.find("\ndiscs ") - 7, "1000000000");
  expect_has(refusal(big), {"cache.txt", "claims 1000000000 discs"});
  std::string huge = good;
  huge.replace(huge.find("\ndiscs ") + 7,
               huge.find('\n', huge.find("\ndiscs ") + 1) - huge.find("\ndiscs ") - 7,
               "18446744073709551615");
  expect_has(refusal(huge), {"cache.txt", "claims"});
  std::string none = good.substr(0, good.find("\ndiscs ")) + "\ndiscs 0\nend 0000000000000000\n";
  expect_has(refusal(none), {"cache.txt", "no discs"});
  // A changed disc value without its hash; a line that is not three numbers.
  std::string edited = good;
  edited[good.find("\ndiscs ") + 20] ^= 1;
  expect_has(refusal(edited), {"cache.txt"});
  expect_has(refusal("rockcut-specimen 1\nshape rectangle\ndiscs 1\n1 2\n"), {"cache.txt"});
  expect_has(refusal("rockcut-specimen 2\nwidht 0.1\n"), {"cache.txt:2", "widht"});
  expect_has(refusal("hello\n"), {"cache.txt:1", "not a rockcut specimen"});
}

TEST(SpecimenFile, DiscsThatNoGenerationOfTheRecipeMakesAreRefused) {
  expect_has(refusal(crafted([](Specimen& s) { s.r[7] = 0.5; })), {"disc 8", "radius outside"});
  expect_has(refusal(crafted([](Specimen& s) { s.x[3] += 1.0; })),
             {"disc 4", "outside the specimen's box"});
  expect_has(refusal(crafted([](Specimen& s) {
               for (double& x : s.x) x += 0.5 * s.spec.width;
             })),
             {"outside the specimen's box"});
  expect_has(refusal(crafted([](Specimen& s) {
               for (double& r : s.r) r *= 5.0;
             })),
             {"radius outside"});
  expect_has(refusal(crafted([](Specimen& s) {
               const size_t half = s.size() / 2;
               s.x.resize(half);
               s.y.resize(half);
               s.r.resize(half);
             })),
             {"porosity", "far from the target"});
  expect_has(refusal(crafted([](Specimen& s) { s.y[0] = NAN; })), {"cache.txt"});
  expect_has(refusal(crafted([](Specimen& s) { s.r[0] = -1e-4; })), {"disc 1"});
}

TEST(SpecimenFile, OnlyThisRecipesCacheStandsIn) {
  const std::string path = temp("cache.txt");
  save_specimen(shared(), path);
  Specimen out;
  std::string why;
  EXPECT_TRUE(load_specimen_cache(path, small_spec(), 5, out, why)) << why;
  EXPECT_EQ(out.x, shared().x);
  EXPECT_FALSE(load_specimen_cache(path, small_spec(), 6, out, why));
  expect_has(why, {path.c_str(), "another recipe"});
  SpecimenSpec denser = small_spec();
  denser.density = 3000;  // the generation's dynamics depend on it
  EXPECT_FALSE(load_specimen_cache(path, denser, 5, out, why));
  // A header edited to another recipe no longer matches the hash it carries.
  std::string text = slurp(path);
  text.replace(text.find("\nseed 5\n"), 8, "\nseed 6\n");
  spit(path, text);
  EXPECT_FALSE(load_specimen_cache(path, small_spec(), 6, out, why));
  expect_has(why, {"recipe hash"});
  // A version-1 cache (no recipe hash) is rebuilt, never trusted.
  spit(path, "rockcut-specimen 1\nshape rectangle\nseed 5\n" + text.substr(text.find("x0 ")));
  EXPECT_FALSE(load_specimen_cache(path, small_spec(), 5, out, why));
  std::remove(path.c_str());
}

TEST(SpecimenFile, AStaleOrDamagedCacheIsRebuiltAndAForeignFileIsNotOverwritten) {
  const std::string path = temp("rebuilt.txt");
  spit(path, "rockcut-specimen 2\nshape rectangle\ndiscs 0\n");
  const Specimen s = specimen_from_cache(path, small_spec(), 5);
  EXPECT_EQ(s.x, shared().x);  // generated afresh: the same bits as make_specimen
  Specimen out;
  std::string why;
  EXPECT_TRUE(load_specimen_cache(path, small_spec(), 5, out, why)) << why;
  const std::string foreign = temp("notes.toml");
  spit(foreign, "title = \"my notes\"\n");
  try {
    specimen_from_cache(foreign, small_spec(), 5);
    FAIL() << "a foreign file was taken for a cache";
  } catch (const std::runtime_error& e) {
    expect_has(e.what(), {foreign.c_str(), "not a rockcut specimen file"});
  }
  EXPECT_EQ(slurp(foreign), "title = \"my notes\"\n");
  std::remove(path.c_str());
  std::remove(foreign.c_str());
}

// The estimate is the solid area over the mean disc area, E[pi r^2] for r uniform in
// [rmin, rmax]: the packing built holds within 10 % of it (porosity 0.17 against 0.16,
// and the floaters removed).
TEST(SpecimenEstimate, MatchesTheDiscsBuilt) {
  const SpecimenEstimate e = estimate_specimen(small_spec());
  const double er2 = (0.4e-3 * 0.4e-3 + 0.4e-3 * 0.6e-3 + 0.6e-3 * 0.6e-3) / 3.0;
  EXPECT_NEAR(e.discs, 0.84 * 0.012 * 0.012 / (M_PI * er2), 1e-9);
  EXPECT_NEAR(double(shared().size()), e.discs, 0.1 * e.discs);
  EXPECT_DOUBLE_EQ(e.bytes, e.discs * kBytesPerDisc);
  SpecimenSpec c = small_spec();
  c.shape = SpecimenShape::kCircle;
  c.diameter = 0.02;
  EXPECT_NEAR(estimate_specimen(c).discs, 0.84 * M_PI * 1e-4 / (M_PI * er2), 1e-9);
  EXPECT_EQ(specimen_size_problem(small_spec(), 1e6), "");
  const std::string p = specimen_size_problem(small_spec(), 10);
  expect_has(p, {"about 152 discs (about 0.152 MB of memory)", "above the limit of 10 discs"});
}

TEST(SpecimenProgress, GenerationShowsAProgressLine) {
  const std::string log = temp("progress.log");
  std::FILE* f = std::fopen(log.c_str(), "w");
  ProgressOptions po;
  po.out = f;
  po.mode = ProgressMode::kPlain;
  po.plain_period = 0.0;  // every check prints: the test sees the line move
  SpecimenSpec s = small_spec();
  s.width = s.height = 0.006;
  const Specimen sp = make_specimen(s, 1, &po);
  std::fclose(f);
  const std::string text = slurp(log);
  expect_has(text, {"specimen generation: step ", " discs ", "%  ETA", "done in"});
  // The line does not change the packing.
  EXPECT_EQ(sp.x, make_specimen(s, 1).x);
  std::remove(log.c_str());
}
