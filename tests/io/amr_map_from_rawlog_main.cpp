// Test driver for apps/amr-map/from_rawlog.cpp (the lead's amr-map main registers the same command).
#include "amr/core/app.hpp"

namespace amr::mapapp {
void addFromRawlogCommand(CLI::App& app);
}

int main(int argc, char** argv) {
  CLI::App app{"amr-map (test driver: from-rawlog only)"};
  app.name("amr-map");
  amr::app::setupApp(app);
  app.require_subcommand(1);
  amr::mapapp::addFromRawlogCommand(app);
  return amr::app::guardedMain(app, argc, argv, [] { return 0; });
}
