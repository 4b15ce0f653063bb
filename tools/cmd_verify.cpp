// rockcut verify [DIR] --out OUT [--case NAME]... [--readme FILE] [--check-readme FILE]
// Runs the verification suite (verification/README.md): every case's scene, its
// measured and analytical values; exit 1 if a checked quantity is out of tolerance.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "drivers/scene.hpp"
#include "io/atomic_file.hpp"
#include "studies/verification.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
namespace {

struct VerifyArgs {
  VerificationOptions opt;
  std::string readme, check_readme;
  bool verbose = false;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int verify(VerifyArgs a) {
  a.opt.quiet = !a.verbose;
  std::filesystem::create_directories(a.opt.out);
  const std::vector<VerificationRow> rows = run_verification(a.opt);
  const std::string table = verification_table(rows);
  write_file_atomic(a.opt.out + "/verification.md", table);
  std::fputs(table.c_str(), stdout);
  size_t failed = 0;
  for (const VerificationRow& r : rows) failed += !r.pass;
  if (!a.readme.empty())
    write_file_atomic(a.readme, replace_verification_table(slurp(a.readme), table));
  int rc = failed ? 1 : 0;
  if (!a.check_readme.empty() && verification_table_of(slurp(a.check_readme)) != table) {
    std::fprintf(stderr,
                 "rockcut verify: the table in %s differs from this run's (%s/verification.md); "
                 "regenerate it with  rockcut verify %s --out %s --readme %s\n",
                 a.check_readme.c_str(), a.opt.out.c_str(), a.opt.dir.c_str(), a.opt.out.c_str(),
                 a.check_readme.c_str());
    rc = 1;
  }
  std::printf("%zu quantities, %zu out of tolerance\n", rows.size(), failed);
  return rc;
}

const RegisterCommand reg("verify", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<VerifyArgs>();
  a->opt.dir = "verification";
  app.description("run the verification suite: scenes with analytical results");
  app.add_option("dir", a->opt.dir, "the suite's folder (default: verification)");
  app.add_option("--out", a->opt.out, "folder for the runs and verification.md")->required();
  app.add_option("--case", a->opt.cases, "run only this case (repeatable)");
  app.add_option("--readme", a->readme, "write the table into this README, between its markers");
  app.add_option("--check-readme", a->check_readme,
                 "fail unless this README holds the same table (what ctest runs)");
  app.add_flag("--verbose", a->verbose, "print each quantity as it is measured");
  return [a] { return verify(*a); };
});

}  // namespace
}  // namespace rockcut::tools
