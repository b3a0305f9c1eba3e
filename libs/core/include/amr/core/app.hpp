#pragma once
// Conventions every amr app follows (MRPT-app style, see docs/apps.md):
//   --help, --version, --config FILE.ini (CLI11: "[section]" keys map to options), and
//   exit codes 0 ok, 1 internal failure, 2 bad input, 3 no solution,
//   with one line "TOOL: error: MESSAGE" on stderr.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace amr::app {

/// Sets --version and the INI --config option on a CLI11 app.
void setupApp(CLI::App& app);

/// Adds --check to an app whose body calls stopAfterCheck(): validate the options and the inputs, then exit 0
/// (or 2 with the message) without running or writing anything (RunLog writes nothing while checking).
/// `amr-eval batch` runs every command of a manifest with --check before the first run starts.
void addCheckFlag(CLI::App& app);
/// True when --check was given (the run log and every output are off).
bool checkOnly();
/// Call where the inputs are validated and nothing is written yet: with --check, prints
/// "TOOL: check: options and inputs are valid" and returns true (the app then returns kExitOk).
bool stopAfterCheck(const std::string& tool);

/// Parses argv with `app`, then runs `body`, mapping exceptions to exit codes (amr::Interrupted to
/// 128 + signal). A RunLog that is live when an exception escapes, or that the exception destroyed on its
/// way out, is written with "complete": false, the error and that exit code. SIGINT/SIGTERM handlers are
/// installed for the body (amr/core/interrupt.hpp).
int guardedMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

/// Parses "a,b,c" into exactly n numbers; throws BadInput naming `what` otherwise.
std::vector<double> parseNumbers(const std::string& text, size_t n, const std::string& what);

}  // namespace amr::app
