// rockcut: ParaView reads a cut's results.xdmf and draws what the crack maps show: the
// discs, the cracks coloured by type (tensile red, shear blue) and the pick outline
// (green), through tools/pv_render.py under pvbatch. Skipped where ParaView or xvfb-run
// is missing (Debian: paraview, python3-paraview, xvfb).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "render/image.hpp"

namespace fs = std::filesystem;

namespace {

bool have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

// xvfb-run -a can leave its Xvfb running with no parent: one was found long after a suite
// had passed. Each try's server has its -auth file under this program's TMPDIR
// (tests/support/test_main.cpp), so a server left there is this test's. ("[X]vfb": the
// pattern then does not match the shell that runs pkill.)
void stop_stray_servers() {
  const char* tmp = std::getenv("TMPDIR");
  if (!tmp || !*tmp) return;
  const std::string kill = "pkill -f '[X]vfb .*-auth " + std::string(tmp) + "/' >/dev/null 2>&1";
  [[maybe_unused]] const int rc = std::system(kill.c_str());  // 1: none was left
}

}  // namespace

TEST(ParaView, DrawsDiscsCracksByTypeAndThePick) {
  if (!have("pvbatch") || !have("xvfb-run")) GTEST_SKIP() << "pvbatch or xvfb-run not installed";
  const std::string data = ROCKCUT_TEST_DATA, root = data + "/../..";
  const std::string out = (fs::temp_directory_path() / "rockcut_paraview").string();
  fs::remove_all(out);
  const std::string run =
      std::string(ROCKCUT_BINARY) + " run " + root + "/scenes/cut.toml --out " + out +
      " --quiet --threads 1 --set material=" + data + "/prov5.toml" +
      " --set block.width_mm=30 --set block.height_mm=20 --set pick.cut_depth_mm=8" +
      " --set cut.stop_penetration_mm=0.6 --set output.movie_every_mm=0" +
      " --set output.image_width_px=320 --set output.image_height_px=200" +
      " --set output.maps_at_mm=[0.3,0.6]";
  ASSERT_EQ(std::system(run.c_str()), 0) << run;
  const std::string png = out + "/paraview.png";
  const std::string draw = "xvfb-run -a pvbatch " + root + "/tools/pv_render.py " + out +
                           "/results.xdmf " + png + " --size 800x500 > " + out +
                           "/pvbatch.log 2>&1";
  // Up to three tries, two seconds apart: xvfb-run's server can fail to start or to take
  // the connection on a loaded machine ("Xvfb failed to start", "bad X server
  // connection"; twice in a row under the suite's parallel tests), which is not what this
  // test looks at. A fault of the script or of the results fails every try.
  int rc = std::system(draw.c_str());
  for (int attempt = 2; rc != 0 && attempt <= 3; ++attempt) {
    std::ifstream log(out + "/pvbatch.log");
    std::cerr << "pvbatch failed (try " << attempt - 1 << "):\n" << log.rdbuf() << "\n";
    std::this_thread::sleep_for(std::chrono::seconds(2));
    rc = std::system(draw.c_str());
  }
  stop_stray_servers();
  ASSERT_EQ(rc, 0) << draw << " (see " << out << "/pvbatch.log)";
  const rockcut::render::Image img = rockcut::render::read_png(png);
  ASSERT_EQ(img.width, 800);
  size_t red = 0, blue = 0, green = 0, grey = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width - 120; ++x) {  // the colour bar is on the right
      const uint8_t* p = img.px(x, y);
      const int r = p[0], g = p[1], b = p[2];
      red += r > 180 && g < 60 && b < 60;
      blue += b > 180 && r < 60 && g < 100;
      green += g > 110 && r < 60 && b < 80;
      grey += std::abs(r - 184) < 12 && std::abs(g - 184) < 12 && std::abs(b - 184) < 12;
    }
  EXPECT_GT(red, 50u) << "no tensile cracks drawn";
  EXPECT_GT(blue, 3u) << "no shear cracks drawn";
  EXPECT_GT(green, 300u) << "no pick outline drawn";
  EXPECT_GT(grey, 10000u) << "no discs drawn";
}
