// sphkit: the command-line front end (headless runs, scene info). Subcommands: commands.hpp.
#include <exception>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "sph/parallel/parallel_for.hpp"
#ifdef SPH_HAVE_MPI
#include "mpi_run.hpp"
#endif

namespace sphkit {
void error(const std::string& msg) {
  std::cerr << "sphkit: " << msg << "\n";
}

namespace {
/// A check that the option's value is a number for which `ok` holds, else "must be <what>, got <value>".
CLI::Validator numberCheck(bool (*ok)(double), const char* what, const char* name) {
  return CLI::Validator(
      [ok, what](std::string& s) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || used == 0) return "must be a number, got " + s;
        return ok(v) ? std::string() : std::string("must be ") + what + ", got " + s;
      },
      name);
}
}  // namespace

CLI::Validator positiveNumber() {
  return numberCheck([](double v) { return v > 0; }, "> 0", "POSITIVE");
}
CLI::Validator nonNegativeNumber() {
  return numberCheck([](double v) { return v >= 0; }, ">= 0", "NONNEGATIVE");
}
CLI::Validator threadCount() {
  return CLI::Range(1, sph::kMaxThreads);
}
}  // namespace sphkit

int main(int argc, char** argv) {
#ifdef SPH_HAVE_MPI
  sphkit::mpi::start(argc, argv);  // docs/mpi.md: ranks > 0 are silent
#endif
  CLI::App app{
      "sphkit: 2D and 3D SPH fluid simulation (weakly compressible SPH, divergence-free SPH, position-based fluids).\n"
      "Run `sphkit <command> --help` for the options of a command."};
  app.set_version_flag("--version", std::string("sphkit ") + SPH_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  using Factory = sphkit::Command (*)(CLI::App&);
  const Factory kCommands[] = {
      sphkit::addRunCommand,  sphkit::addInfoCommand,   sphkit::addValidateCommand, sphkit::addBenchCommand,
#ifdef SPH_HAVE_VIEWER
      sphkit::addViewCommand, sphkit::addRenderCommand,
#endif
  };
  std::vector<sphkit::Command> commands;
  for (Factory f : kCommands) commands.push_back(f(app));

  // `sphkit frob` read as "A subcommand is required": name the unknown command and the known ones
  std::string known;
  bool isCommand = false;
  for (const auto& c : commands) {
    known += (known.empty() ? "" : ", ") + c.app->get_name();
    isCommand = isCommand || (argc > 1 && c.app->check_name(argv[1]));
  }
  if (argc > 1 && argv[1][0] != '-' && !isCommand) {
    sphkit::error(std::string("unknown command '") + argv[1] + "'; the commands are " + known + " (sphkit --help)");
    return sphkit::kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return sphkit::kBadInput;
  }
  for (auto& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const std::exception& e) {
#ifdef SPH_HAVE_MPI
      // the other ranks may wait in a collective call: stop them all
      if (sphkit::mpi::size() > 1) sphkit::mpi::abort(std::string("error: ") + e.what(), sphkit::kError);
#endif
      sphkit::error(std::string("error: ") + e.what());
      return sphkit::kError;
    }
  }
  return sphkit::kBadInput;
}
