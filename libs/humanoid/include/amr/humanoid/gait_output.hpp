#pragma once
// amr-gait's outputs in the run-log format (docs/formats.md, docs/humanoid.md): steps.csv, footsteps.csv,
// com.tum, com.rawlog (MRPT viewers), gait.png (top view, over the map when there is one), gait_time.png.
#include <filesystem>

#include "amr/humanoid/biped_ik.hpp"
#include "amr/humanoid/gait.hpp"
#include "amr/maps/occupancy_grid.hpp"

namespace amr::humanoid {

void writeStepsCsv(const FootstepPlan& plan, const GaitResult& r, const std::filesystem::path& file);
void writeFootstepsCsv(const FootstepPlan& plan, const std::filesystem::path& file);
/// CoM poses (x, y, z = h, heading of the body) at every sample.
void writeComTum(const FootstepPlan& plan, const GaitResult& r, const std::filesystem::path& file);
/// CoM path as an odometry-only rawlog (one step every `every` samples) so MRPT's RawLogViewer opens it.
void writeComRawlog(const FootstepPlan& plan, const GaitResult& r, const std::filesystem::path& file, int every);
/// Top view: soles (left blue, right red), ZMP, ZMP reference and CoM; over `map` when given.
void drawTopView(const FootstepPlan& plan, const GaitResult& r, const maps::OccupancyGrid* map,
                 const std::filesystem::path& png);
/// joints.csv: t, the floating base (base_x, base_y, base_z, base_yaw) and one column per joint (rad).
void writeJointsCsv(const BipedModel& model, const IkResult& ik, const std::filesystem::path& file);
/// x(t) and y(t) of the CoM, ZMP and ZMP reference.
void drawTimePlot(const GaitResult& r, const std::filesystem::path& png);

}  // namespace amr::humanoid
