#pragma once
// Probabilistic roadmap (see prm.cpp): learning phase, multi-query reuse, saving and loading the roadmap.
#include <filesystem>
#include <memory>

#include "amr/planning/planner.hpp"

namespace amr::planning {

struct PrmOptions {
  size_t k = 10;             ///< neighbours tried per new node
  size_t nodes = 1000;       ///< learning phase: at most this many nodes ...
  size_t components = 1;     ///< ... or stop when the roadmap has at most this many components
  size_t maxNodes = 20000;   ///< enhancement when a query fails: grow up to this many nodes
};

class PrmPlanner : public Planner {
 public:
  virtual size_t roadmapNodes() const = 0;
  /// Forgets the roadmap (the next query learns a new one).
  virtual void clearRoadmap() = 0;
  /// Writes the roadmap with the identity of its C-space (size, resolution, origin, robot radius, free cells).
  virtual void saveRoadmap(const std::filesystem::path& file) const = 0;
  /// Loads a roadmap saved for the same C-space (after setup()); BadInput naming the file otherwise.
  virtual void loadRoadmap(const std::filesystem::path& file) = 0;
};

std::unique_ptr<PrmPlanner> makePrmPlanner(const PrmOptions& opt);

}  // namespace amr::planning
