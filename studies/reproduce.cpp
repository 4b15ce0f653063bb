// rockcut: the paper's study end to end (see reproduce.hpp).
#include "studies/reproduce.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/atomic_file.hpp"
#include "io/child_process.hpp"
#include "io/provenance.hpp"
#include "io/read_file.hpp"
#include "io/signals.hpp"
#include "setup/material_io.hpp"
#include "studies/paper_reference.hpp"

namespace rockcut {

namespace {

std::string fmt(double v, int prec = 3) { return format_g(v, prec); }

// Runs one scene as a child, its output in its folder; returns its summary, empty when
// it failed (said on stderr) or was stopped.
nlohmann::json run_scene(const std::string& what, const std::string& scene, const std::string& out,
                         const std::vector<std::string>& sets) {
  std::filesystem::create_directories(out);
  std::vector<std::string> argv = {self_executable(), "run", scene, "--out", out, "--quiet"};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  const ChildExit e = run_child(argv, {out + "/stdout.log", out + "/stderr.log", true});
  if (!e.ok()) {
    std::fprintf(stderr, "reproduce: %s failed (%s); see %s/stderr.log\n", what.c_str(),
                 e.describe().c_str(), out.c_str());
    return {};
  }
  return read_json_file(out + "/summary.json", "run summary");
}

std::string base64_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t k = 0;
  for (; k + 2 < d.size(); k += 3) {
    const unsigned v = (uint8_t(d[k]) << 16) | (uint8_t(d[k + 1]) << 8) | uint8_t(d[k + 2]);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (k < d.size()) {
    const unsigned v = (uint8_t(d[k]) << 16) | (k + 1 < d.size() ? uint8_t(d[k + 1]) << 8 : 0);
    out += {t[v >> 18], t[(v >> 12) & 63], k + 1 < d.size() ? t[(v >> 6) & 63] : '=', '='};
  }
  return out;
}

std::string image(const std::string& dir, const std::string& rel) {
  return std::filesystem::exists(dir + "/" + rel) ? "![" + rel + "](" + rel + ")\n\n"
                                                  : "(" + rel + " not drawn)\n\n";
}

std::string machine_text() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

}  // namespace

std::string table2_markdown() {
  std::ostringstream o;
  o << "| rock | UCS target | UCS calibrated | tensile target | tensile calibrated | E target | E "
       "calibrated | nu target | nu calibrated |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : paper::kTable2) {
    CalibrationRecord rec;
    try {
      (void)load_material(find_material("rock" + std::to_string(row.rock)), nullptr, &rec);
    } catch (const std::exception&) {
    }
    auto cal = [&](double mean, double spread) {
      return rec.present ? fmt(mean) + " (spread " + fmt(spread, 2) + ")" : std::string("n/a");
    };
    o << "| " << row.rock << " | " << row.ucs_MPa << " | " << cal(rec.ucs_MPa, rec.ucs_spread_MPa)
      << " | " << row.tensile_MPa << " | " << cal(rec.tensile_MPa, rec.tensile_spread_MPa) << " | "
      << row.E_GPa << " | " << cal(rec.E_GPa, rec.E_spread_GPa) << " | " << row.poisson << " | "
      << cal(rec.poisson, rec.poisson_spread) << " |\n";
  }
  o << "\nUCS and tensile strength in MPa, E in GPa; calibrated values are means over the "
       "calibration seeds with their spread (max - min), from materials/rockN.toml.\n";
  return o.str();
}

std::string cut_markdown(const nlohmann::json& s) {
  if (s.empty()) return "The default cut failed; see its folder.\n";
  std::ostringstream o;
  auto num = [&](const char* k) {
    return s.contains(k) && s[k].is_number() ? fmt(s[k].get<double>()) : "n/a";
  };
  o << "| quantity | simulated | paper |\n|---|---|---|\n"
    << "| tensile / shear microcracks | " << s["cracks"]["tensile"] << " / " << s["cracks"]["shear"]
    << " | |\n"
    << "| main chip length, detached (intact-bond clusters) [mm] | " << num("main_chip_length_mm")
    << " | 33 (simulation), 38 (test) |\n"
    << "| main chip length, outlined by the cracks [mm] | " << num("outlined_chip_length_mm")
    << " | 33 (simulation), 38 (test) |\n"
    << "| peak cutting force [kN/m] | " << fmt(s.value("peak_cutting_force_N", 0.0) * 1e-3)
    << " at " << num("peak_penetration_mm")
    << " mm | rises to a peak, drops when the chip forms |\n"
    << "| crushing zone [mm^2] | " << num("crushing_zone_area_mm2") << " | |\n"
    << "| radial cracks (chains / branches) | " << num("radial_cracks") << " / "
    << num("radial_branches") << " | |\n";
  const auto& se = s["specific_energy"];
  o << "\nSpecific energy three ways: crack proxy n/S = "
    << fmt(se.value("crack_proxy_per_mm2", 0.0))
    << " per mm^2 (the paper's E/E0), work / volume = " << fmt(se.value("work_MJ_per_m3", 0.0))
    << " MJ/m^3, mean force / section = " << fmt(se.value("force_over_section_MJ_per_m3", 0.0))
    << " MJ/m^3.\n";
  const auto& an = s["analytical"];
  if (an.contains("evans_N_per_m"))
    o << "\nAnalytical estimates per metre (width "
      << fmt(an["width_assumed_m"].get<double>() * 1e3) << " mm assumed) beside the simulated peak "
      << fmt(s.value("peak_cutting_force_N", 0.0) * 1e-3) << " kN/m: Evans "
      << fmt(an["evans_N_per_m"].get<double>() * 1e-3) << ", Goktan "
      << fmt(an["goktan_N_per_m"].get<double>() * 1e-3) << ", Nishimatsu "
      << fmt(an["nishimatsu_N_per_m"].get<double>() * 1e-3) << " kN/m.\n";
  return o.str();
}

std::string report_html(const std::string& md, const std::string& dir) {
  std::ostringstream o;
  o << "<!doctype html><meta charset=utf-8><title>rockcut reproduction report</title>"
       "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:"
       "collapse}"
       "td,th{border:1px solid #aaa;padding:3px 6px}img{max-width:100%}</style>\n";
  std::istringstream in(md);
  std::string line;
  bool table = false;
  while (std::getline(in, line)) {
    const bool row = !line.empty() && line[0] == '|';
    if (table && !row) o << "</table>\n";
    if (row && line.find("---") != std::string::npos) continue;
    if (row) {
      if (!table) o << "<table>";
      o << "<tr>";
      std::stringstream cells(line.substr(1));
      std::string c;
      while (std::getline(cells, c, '|')) o << "<td>" << c << "</td>";
      o << "</tr>\n";
    } else if (line.rfind("![", 0) == 0) {
      const std::string file =
          line.substr(line.find('(') + 1, line.rfind(')') - line.find('(') - 1);
      o << "<p><img src=\"data:image/png;base64," << base64_file(dir + "/" + file) << "\"></p>\n";
    } else if (line.rfind("## ", 0) == 0) {
      o << "<h2>" << line.substr(3) << "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      o << "<h1>" << line.substr(2) << "</h1>\n";
    } else if (!line.empty()) {
      o << "<p>" << line << "</p>\n";
    }
    table = row;
  }
  if (table) o << "</table>\n";
  return o.str();
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// What the report is made of.
struct Parts {
  nlohmann::json ucs, cut;  // summaries; empty when the run failed
  std::vector<StudyRun> studies;
  LongCutStudy long_cut;                              // seeds 0 when not run
  std::vector<std::pair<std::string, double>> times;  // part, seconds
};

// The linear cut over seeds (scenes/cut-long.toml); --quick shrinks it to a smoke run
// that forms no chip train.
int run_long_cut_part(const ReproduceOptions& a, const SweepOptions& so, Parts& p) {
  // Two seeds by default, one round of a 2-core machine (~300 s): three would take a
  // second round and the default past 15 minutes (1156 s measured with 3).
  const int seeds = a.long_cut_seeds >= 0 ? a.long_cut_seeds : (a.quick ? 1 : 2);
  if (seeds == 0) return 0;
  std::vector<std::string> sets;
  if (a.quick)
    sets = {"block.width_mm=40",         "block.height_mm=16",      "pick.cut_depth_mm=6",
            "cut.stop_travel_mm=10",     "output.maps_at_mm=[8.0]", "output.image_width_px=800",
            "output.image_height_px=500"};
  const auto t = Clock::now();
  p.long_cut = run_long_cut_study(a.out + "/long-cut",
                                  std::string(ROCKCUT_SOURCE_DIR) + "/scenes/cut-long.toml", seeds,
                                  sets, so);
  if (stop_requested()) return 128 + stop_signal();
  p.times.push_back({"long cut (" + std::to_string(seeds) + " seeds)", since(t)});
  return 0;
}

// Runs the UCS test, the default cut, the two studies and the long cut. Returns 0, or 128 + the
// signal when one stopped them.
int run_parts(const ReproduceOptions& a, const StudyFigures& figures, Parts& p) {
  const std::string root = ROCKCUT_SOURCE_DIR;
  // Fig. 4b: a UCS test of rock 5.
  auto t = Clock::now();
  std::vector<std::string> ucs_sets;
  if (a.quick) ucs_sets = {"specimen.width_mm=15", "specimen.height_mm=30"};
  p.ucs = run_scene("the UCS test", root + "/scenes/ucs.toml", a.out + "/ucs-rock5", ucs_sets);
  if (stop_requested()) return 128 + stop_signal();
  p.times.push_back({"UCS test of rock 5", since(t)});
  // Fig. 7 and 9a: the default cut.
  t = Clock::now();
  std::vector<std::string> cut_sets = {"output.maps_at_mm=[0.5, 1.0, 1.5, 2.0]",
                                       "output.movie_every_mm=0"};
  if (a.quick)
    cut_sets = {"block.width_mm=30",
                "block.height_mm=16",
                "pick.cut_depth_mm=6",
                "cut.stop_penetration_mm=1.5",
                "output.maps_at_mm=[0.5, 1.0, 1.5]",
                "output.movie_every_mm=0",
                "output.image_width_px=800",
                "output.image_height_px=500"};
  p.cut = run_scene("the default cut", root + "/scenes/cut.toml", a.out + "/cut-rock5", cut_sets);
  if (stop_requested()) return 128 + stop_signal();
  p.times.push_back({"default cut (rock 5, r = 2 mm)", since(t)});
  // Sections 5 and 6.
  SweepOptions so;
  so.jobs =
      a.jobs > 0 ? a.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int seeds = a.seeds > 0 ? a.seeds : (a.quick ? 1 : 3);
  for (const char* kind : {"corner-radius", "rock-strength"}) {
    t = Clock::now();
    p.studies.push_back(run_named_study(kind, a.out + "/" + kind, root + "/scenes/cut.toml", seeds,
                                        a.quick, {}, so));
    if (stop_requested()) return 128 + stop_signal();
    if (figures) figures(p.studies.back(), a.out + "/" + kind);
    p.times.push_back(
        {std::string(kind) + " study (" + std::to_string(seeds) + " seeds)", since(t)});
  }
  return run_long_cut_part(a, so, p);
}

// The linear cutting test beside Evans and Nishimatsu: the long-cut study's table, its
// own title dropped.
std::string long_cut_section(const LongCutStudy& s, const std::string& dir, bool quick) {
  std::string md = "## Linear cut: mean force and specific energy over seeds\n\n";
  if (s.seeds == 0)
    return md + "Not run (`--long-cut-seeds 0`); `rockcut study long-cut` runs it alone.\n\n";
  md += quick ? "QUICK mode: a 10 mm cut of a small block, too short for a train of chips.\n\n"
              : "scenes/cut-long.toml: 50 mm of travel at 15 mm depth, 2 m/s, r = 2 mm, rock "
                "5. The paper reports no long cut; Evans' and Nishimatsu's mean forces are its "
                "analytical references (docs/dev/model.md). At 2 m/s the mean force is not "
                "quasi-static: on the accuracy check's block (2 mm of penetration, 8 seeds) "
                "the mean cutting force at 2 m/s is 2.3x [1.9, 2.9] its value at the paper's "
                "1 m/min (docs/findings/accuracy.md), and over this long cut itself 0.5 m/s "
                "gives a mean force and a work per removed volume both 66 % lower (4 seeds, "
                "docs/findings/long-cut.md), so these ratios overstate a slow-feed cut's "
                "several times over. `--long-cut-seeds 8` gives intervals to trust: four "
                "rounds of ~300 s on 2 cores instead of one.\n\n";
  std::string t = long_cut_markdown(s);
  t.erase(0, t.find("\n\n") + 2);
  return md + t + "\n" + image(dir, "long-cut/runs/s1/force.png") +
         image(dir, quick ? "long-cut/runs/s1/crackmap_8.00mm.png"
                          : "long-cut/runs/s1/crackmap_48.00mm.png");
}

std::string report_markdown(const ReproduceOptions& a, const Parts& p, double total_s) {
  std::ostringstream md;
  const nlohmann::json prov = provenance();
  md << "# rockcut: reproduction of the roadheader-pick PFC2D study\n\n"
     << "Version " << prov["version"].get<std::string>() << ", git "
     << prov["git_hash"].get<std::string>() << ", " << prov["date_utc"].get<std::string>() << ", "
     << machine_text() << (a.quick ? ", QUICK mode (small blocks, 1 seed)" : "")
     << ".\n\n## Table 2: the five rocks, target and calibrated\n\n"
     << table2_markdown() << "\n## Fig. 4b: stress-strain curve of rock 5\n\n";
  if (!p.ucs.empty())
    md << "UCS " << fmt(p.ucs.value("ucs_MPa", 0.0)) << " MPa, E " << fmt(p.ucs.value("E_GPa", 0.0))
       << " GPa, nu " << fmt(p.ucs.value("poisson", 0.0))
       << " on this run's specimen (seed 1).\n\n";
  md << image(a.out, "ucs-rock5/stress_strain.png")
     << "Fig. 4a (the failed specimen) is not drawn: the lab-test library returns the curve, not "
        "the final state.\n\n"
     << "## Fig. 7: the fragmentation process in rock 5\n\n"
     << cut_markdown(p.cut) << "\n";
  for (const char* pen : {"0.50", "1.00", "1.50"})
    md << image(a.out, std::string("cut-rock5/crackmap_") + pen + "mm.png");
  md << image(a.out, "cut-rock5/cracks.png") << "## Fig. 9a: cutting force against penetration\n\n"
     << image(a.out, "cut-rock5/force.png");
  md << "## Fig. 10 and Table 3: corner radius\n\n"
     << study_markdown(p.studies[0].stats, p.studies[0].trends) << "\n"
     << image(a.out, "corner-radius/fig10_corner_radius.png")
     << image(a.out, "corner-radius/specific_energy_bars.png") << "## Fig. 11: rock strength\n\n"
     << study_markdown(p.studies[1].stats, p.studies[1].trends) << "\n"
     << image(a.out, "rock-strength/fig11_rock_strength.png")
     << "Each of the paper's trends is marked reproduced or not in its study's section above, "
        "with the numbers and the criterion.\n\n";
  for (const auto& s : p.studies)
    if (!s.note.empty()) md << "Note: " << s.note << "\n\n";
  md << long_cut_section(p.long_cut, a.out, a.quick);
  md << "## Run time\n\n| part | seconds |\n|---|---|\n";
  for (const auto& [part, sec] : p.times) md << "| " << part << " | " << fmt(sec, 4) << " |\n";
  md << "| total | " << fmt(total_s, 4) << " |\n";
  return md.str();
}

}  // namespace

int reproduce(const ReproduceOptions& a, const StudyFigures& figures) {
  std::filesystem::create_directories(a.out);
  // An earlier report would outlive a run stopped or failed before it writes this one.
  remove_outputs(a.out, {"report.md", "report.html"});
  const auto t0 = Clock::now();
  Parts p;
  if (const int stopped = run_parts(a, figures, p)) return stopped;
  const std::string md = report_markdown(a, p, since(t0));
  write_file_atomic(a.out + "/report.md", md);
  write_file_atomic(a.out + "/report.html", report_html(md, a.out));
  std::printf("reproduce: wrote %s/report.md and report.html in %.1f s\n", a.out.c_str(),
              since(t0));
  return p.cut.empty() || p.ucs.empty() ? 1 : 0;
}

}  // namespace rockcut
