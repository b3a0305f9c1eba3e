#pragma once
// Writing a Plan: plan.json, plan.csv (waypoints in metres) and plan.png (map, roadmap or cells, channel, path).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "amr/planning/planner.hpp"

namespace amr::planning {

/// found, reason, waypoints [[x,y],...] (metres), length (m), min_clearance (m), time_ms, method, stats.
nlohmann::json planToJson(const CSpace& cs, const Plan& plan, const std::string& method);
/// Columns i, x, y, s (arc length, m), clearance (m).
void writePlanCsv(const CSpace& cs, const Plan& plan, const std::filesystem::path& file);
void drawPlan(const CSpace& cs, const Plan& plan, const Query& q, const std::filesystem::path& png);

}  // namespace amr::planning
