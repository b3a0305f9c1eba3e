// libFuzzer targets for every parser the project owns or wraps, compiled once; each fuzz binary
// (fuzz_entry.cpp) names its parser. The input is written to a file with the right name and the parser
// is run on it as the apps do; only amr::BadInput may come out (fuzz_input.hpp).
#include <CLI/CLI.hpp>
#include <cstring>

#include "amr/core/csv.hpp"
#include "amr/core/tum.hpp"
#include "amr/eval/report.hpp"
#include "amr/humanoid/footstep_planner.hpp"
#include "amr/io/importers.hpp"
#include "amr/io/mat_file.hpp"
#include "amr/io/rawlog_reader.hpp"
#include "amr/io/simulator.hpp"
#include "amr/maps/map_io.hpp"
#include "amr/planning/movingai.hpp"
#include "amr/planning/trapezoidal_decomposition.hpp"
#include "fuzz_input.hpp"
#include "amr/maps3d/cloud_io.hpp"

namespace {
using namespace amr;
using fuzz::writeInput;


/// MRCLAM is a folder of five tables: the input is cut into them at 0xFF bytes.
void mrclamFolder(const uint8_t* data, size_t size) {
  const char* names[] = {"Barcodes.dat", "Landmark_Groundtruth.dat", "Robot1_Groundtruth.dat", "Robot1_Odometry.dat",
                         "Robot1_Measurement.dat"};
  const auto dir = fuzz::scratchDir() / "mrclam";
  std::filesystem::create_directories(dir);
  size_t begin = 0;
  for (int k = 0; k < 5; ++k) {
    size_t end = begin;
    while (end < size && data[end] != 0xFF) ++end;
    writeInput("mrclam/" + std::string(names[k]), data + begin, end - begin);
    begin = std::min(size, end + 1);
  }
  io::importMrclam(dir);
}

/// An app's INI --config, parsed by CLI11 as every app's setupApp configures it.
void iniConfig(const uint8_t* data, size_t size) {
  const auto f = writeInput("config.ini", data, size);
  CLI::App app{"fuzz"};
  app.set_config("--config", "", "INI");
  app.allow_config_extras(CLI::config_extras_mode::error);
  double d = 0;
  int i = 0;
  std::string s;
  std::vector<double> v;
  app.add_option("--range-std", d);
  app.add_option("--beams", i);
  app.add_option("--method", s);
  app.add_option("--origin", v);
  auto* sub = app.add_subcommand("laser", "");
  sub->add_option("--steps", i);
  const std::string arg = f.string();
  const char* argv[] = {"fuzz", "--config", arg.c_str()};
  try {
    app.parse(3, const_cast<char**>(argv));
  } catch (const CLI::ParseError&) {  // guardedMain's exit 2
  }
}
}  // namespace

int amr::fuzz::parse(const char* target, const uint8_t* data, size_t size) {
  const auto AMR_TARGET = [target](const char* name) { return std::strcmp(target, name) == 0; };
  return expectOnlyBadInput([&] {
    if (AMR_TARGET("rawlog")) {
      io::readRawlog(writeInput("in.rawlog", data, size));
    } else if (AMR_TARGET("map_image")) {
      maps::loadMap(writeInput("in.pgm", data, size));
    } else if (AMR_TARGET("ros_yaml")) {
      static const uint8_t pgm[] = "P5 4 3 255\n\0\0\xff\xff\xff\xff\xff\xff\xcd\xcd\x00\xff";
      writeInput("map.pgm", pgm, sizeof pgm - 1);
      maps::loadMap(writeInput("in.yaml", data, size));
    } else if (AMR_TARGET("gridmap")) {
      maps::loadMap(writeInput("in.gridmap", data, size));
    } else if (AMR_TARGET("movingai_map")) {
      maps::loadMap(writeInput("in.map", data, size));
    } else if (AMR_TARGET("movingai_scen")) {
      planning::readScen(writeInput("in.scen", data, size));
    } else if (AMR_TARGET("polygons")) {
      planning::readPolygonFile(writeInput("in.poly", data, size));
    } else if (AMR_TARGET("carmen")) {
      io::importCarmen(writeInput("in.log", data, size));
    } else if (AMR_TARGET("mrclam")) {
      mrclamFolder(data, size);
    } else if (AMR_TARGET("victoria_park")) {
      io::importVictoriaPark(writeInput("in.txt", data, size));
    } else if (AMR_TARGET("mat_file")) {
      io::readMatFile(writeInput("in.mat", data, size));
    } else if (AMR_TARGET("tum")) {
      readTum(writeInput("in.tum", data, size));
    } else if (AMR_TARGET("landmarks_csv")) {
      io::readLandmarksCsv(writeInput("in.csv", data, size));
    } else if (AMR_TARGET("csv")) {
      const auto t = CsvTable::read(writeInput("in.csv", data, size));
      for (size_t r = 0; r < t.rows(); ++r)
        for (size_t c = 0; c < t.columns().size(); ++c) (void)parseCsvNumber(t.cell(r, c), t.name(), t.sourceLine(r), "");
    } else if (AMR_TARGET("plan_json")) {
      humanoid::readPlanJson(writeInput("plan.json", data, size));
    } else if (AMR_TARGET("footsteps")) {
      humanoid::readFootstepsCsv(writeInput("footsteps.csv", data, size), humanoid::GaitParams{});
    } else if (AMR_TARGET("run_json")) {
      std::filesystem::create_directories(fuzz::scratchDir() / "run");
      writeInput("run/run.json", data, size);
      eval::collectRuns({fuzz::scratchDir() / "run"});
    } else if (AMR_TARGET("ini")) {
      iniConfig(data, size);
    } else if (AMR_TARGET("pcd")) {
      maps3d::loadPcd(writeInput("in.pcd", data, size));
    } else if (AMR_TARGET("octomap")) {
      maps3d::loadOctomap(writeInput("in.bt", data, size));
    } else {
      std::fprintf(stderr, "fuzz: no parser '%s'\n", target);
      std::abort();
    }
  });
}
