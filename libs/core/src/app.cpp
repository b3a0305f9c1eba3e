#include "amr/core/app.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "amr/core/error.hpp"
#include "amr/core/interrupt.hpp"
#include "amr/core/run_log.hpp"
#include "amr/core/version.hpp"

namespace amr::app {

void setupApp(CLI::App& app) {
  app.set_version_flag("--version", std::string(app.get_name()) + " (amr) " + version());
  app.set_config("--config", "", "INI configuration file: one 'option = value' line per long option, without its --; "
                                  "a subcommand's under [subcommand] (given before the subcommand)");
  app.allow_config_extras(CLI::config_extras_mode::error);  // a misspelt key is an error, not ignored
  app.get_formatter()->column_width(36);
}

namespace {
bool g_check = false;
}  // namespace

void addCheckFlag(CLI::App& app) {
  app.add_flag("--check", g_check,
               "validate the options and inputs, then exit 0 (or 2 naming the problem) without running or writing");
}

bool checkOnly() { return g_check; }

bool stopAfterCheck(const std::string& tool) {
  if (!g_check) return false;
  std::cout << tool << ": check: options and inputs are valid\n";
  return true;
}

namespace {
/// The tool's name as the user typed it, without the directory (CLI11 names an unnamed app by argv[0]).
std::string toolName(const CLI::App& app) { return std::filesystem::path(app.get_name()).filename().string(); }

/// The one error path of every app: one line on stderr, and the run log (live, or destroyed by the
/// exception on its way here) written with the message and the exit status the process returns.
int report(CLI::App& app, const std::string& msg, int code) {
  std::cerr << toolName(app) << ": error: " << msg << "\n";
  if (RunLog* log = RunLog::current(); log && !log->finished()) {
    try {
      log->fail(msg, code);
    } catch (...) {
    }
  }
  RunLog::failAbandoned(msg, code);
  return code;
}
}  // namespace

int guardedMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << toolName(app) << ": error: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  installInterruptHandlers();
  try {
    const int code = body();
    RunLog::failAbandoned("aborted before completion", kExitInternal);  // none, unless the body swallowed an error
    return code;
  } catch (const Interrupted& e) {
    return report(app, e.what(), e.exitCode());
  } catch (const BadInput& e) {
    return report(app, e.what(), kExitBadInput);
  } catch (const NoSolution& e) {
    return report(app, e.what(), kExitNoSolution);
  } catch (const std::bad_alloc&) {
    return report(app, "out of memory", kExitInternal);
  } catch (const std::exception& e) {
    return report(app, e.what(), kExitInternal);
  }
}

std::vector<double> parseNumbers(const std::string& text, size_t n, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const double d = std::stod(item, &used);
      if (item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(d)) throw 0;
      v.push_back(d);
    } catch (...) {
      throw BadInput(what + ": '" + text + "' is not a list of " + std::to_string(n) + " numbers");
    }
  }
  if (v.size() != n)
    throw BadInput(what + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
  return v;
}

}  // namespace amr::app
