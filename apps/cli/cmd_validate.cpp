// sphkit validate [CASE ...]: runs the validation cases (validation/), writes their CSVs and
// summary.json, and turns them into a report (report.md and plots) with validation/report.py: in
// OUT/report by default, in docs/validation (the committed report) only with --update-docs.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <sys/wait.h>

#include "commands.hpp"
#include "sph/io/atomic_file.hpp"
#include "sph/io/shell.hpp"
#include "sph/parallel/parallel_for.hpp"
#include "sph/scene/scene.hpp"
#include "sph/validation/validation.hpp"

namespace fs = std::filesystem;

namespace sphkit {

namespace {

struct ValidateOptions {
  std::vector<std::string> cases, sets;
  std::string resolution = "low", out = "out/validation", report;
  int threads = 0;
  double supportRatio = 2;
  bool noReport = false, list = false, updateDocs = false, noSchemeRuns = false;
};

int runValidate(const ValidateOptions& o) {
  namespace v = sph::validation;
  const auto& all = v::cases();
  if (o.list) {
    for (const auto& c : all) std::printf("%-16s %s\n", c.name.c_str(), c.title.c_str());
    return kOk;
  }
  std::vector<const v::CaseInfo*> chosen;
  for (const auto& name : o.cases) {
    const v::CaseInfo* found = nullptr;
    for (const auto& c : all)
      if (c.name == name) found = &c;
    if (!found) {
      std::string names;
      for (const auto& c : all) names += " " + c.name;
      error("unknown validation case \"" + name + "\" (cases:" + names + ")");
      return kBadInput;
    }
    chosen.push_back(found);
  }
  if (chosen.empty())
    for (const auto& c : all) chosen.push_back(&c);
  // before any case runs (a file named as --out failed with a raw "filesystem error", exit 1,
  // after the first case's run)
  for (const std::string& dir : {o.out, o.report})
    if (const std::string why = dir.empty() ? "" : sph::outputFolderProblem(dir); !why.empty()) {
      error(why);
      return kBadInput;
    }
  if (o.threads > 0) sph::setNumThreads(o.threads);

  v::Options opts;
  opts.resolution = o.resolution == "high" ? v::Resolution::High : v::Resolution::Low;
  opts.outDir = o.out;
  opts.log = &std::cerr;
  opts.overrides = o.sets;
  opts.supportRatio = o.supportRatio;
  opts.schemeRuns = !o.noSchemeRuns;
  std::vector<v::CaseResult> results;
  for (const auto* c : chosen) {
    std::cerr << c->name << ": " << c->title << " (" << o.resolution << " resolution)" << std::endl;
    try {
      results.push_back(c->run(opts));
    } catch (const sph::SceneError& e) {
      // a --set that the case's scene rejects is bad input, as in `sphkit run`
      error(std::string("error: ") + e.what());
      return kBadInput;
    }
  }
  std::ostringstream cmd;
  cmd << "sphkit validate";
  for (const auto* c : chosen) cmd << " " << c->name;
  cmd << " --resolution " << o.resolution;
  if (o.supportRatio != 2) cmd << " --support-ratio " << o.supportRatio;
  if (o.noSchemeRuns) cmd << " --no-scheme-runs";
  for (const auto& x : o.sets) cmd << " --set " << x;
  v::writeSummary(opts, results, cmd.str());

  for (const auto& c : results) {
    std::printf("%s: %s\n", c.name.c_str(), c.title.c_str());
    for (const auto& r : c.runs) {
      std::printf("  %s  (%zu particles, %llu steps, %.1f s)\n", r.label.c_str(), r.particles,
                  static_cast<unsigned long long>(r.steps), r.wallSeconds);
      for (const auto& m : r.metrics) std::printf("    %-28s %12.5g %s\n", m.key.c_str(), m.value, m.unit.c_str());
    }
  }
  std::printf("results: %s\n", (fs::path(o.out) / "summary.json").string().c_str());

  if (o.noReport) return kOk;
  const fs::path source = fs::path(SPH_SOURCE_DIR);
  const fs::path script = source / "validation" / "report.py";
  // The committed report changes only when asked for (make validate): a run's report goes into
  // its own output folder. A subfolder, since the report script keeps its merged summary.json
  // beside report.md and must not overwrite the run's own.
  const fs::path reportDir = o.updateDocs        ? source / "docs" / "validation"
                             : !o.report.empty() ? fs::path(o.report)
                                                 : fs::path(o.out) / "report";
  std::string python = (source / ".venv" / "bin" / "python").string();
  if (!fs::exists(python)) python = "python3";
  const std::string line = sph::shellQuote(python) + " " + sph::shellQuote(script.string()) + " --in " +
                           sph::shellQuote(o.out) + " --out " + sph::shellQuote(reportDir.string());
  std::cerr << "report: " << line << std::endl;
  const int status = std::system(line.c_str());
  if (status != 0) {
    // std::system gives the wait status (exit 1 read 256)
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : status;
    error("the report script failed (exit " + std::to_string(rc) + "); the results are in " + o.out +
          " (matplotlib and numpy come from scripts/install-deps.sh)");
    return kError;
  }
  std::printf("report: %s\n", (reportDir / "report.md").string().c_str());
  return kOk;
}

}  // namespace

Command addValidateCommand(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "validate", "Run the validation cases (experiments and analytic solutions) and write their report");
  auto o = std::make_shared<ValidateOptions>();
  sub->add_option("cases", o->cases, "Cases to run (default: all; --list names them)");
  sub->add_option("--resolution", o->resolution, "low (minutes) or high (the committed report)")
      ->check(CLI::IsMember({"low", "high"}));
  sub->add_option("--out", o->out, "Folder for the CSVs and summary.json")->capture_default_str();
  auto* report = sub->add_option("--report", o->report, "Folder for report.md and its plots (default: OUT/report)");
  sub->add_flag("--update-docs", o->updateDocs,
                "Write the report into docs/validation in the source tree (the committed report; make validate)")
      ->excludes(report);
  sub->add_option("--set", o->sets,
                  "Override a key of every case's scene (key.path=value), to test a hypothesis; a solver's section "
                  "(wcsph.*, dfsph.*, pbf.*) goes to that solver's runs only");
  sub->add_option("--support-ratio", o->supportRatio,
                  "Kernel support radius in particle spacings for the cases that scale it with the resolution (all "
                  "but taylor_green, which runs 4 and 10)")
      ->check(sphkit::positiveNumber())
      ->capture_default_str();
  sub->add_flag("--no-scheme-runs", o->noSchemeRuns,
                "Leave out the runner's extra runs with the specification's density summation (a configuration that "
                "sets the density scheme itself, scripts/validate-configurations.sh)");
  sub->add_flag("--no-report", o->noReport, "Only run and write the CSVs");
  sub->add_flag("--list", o->list, "List the cases and exit");
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(sphkit::threadCount());
  return {sub, [o] { return runValidate(*o); }};
}

}  // namespace sphkit
