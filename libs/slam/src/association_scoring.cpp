// Association precision and recall of a SLAM run against ground truth (see association_scoring.hpp): a map
// landmark is labelled with the majority true landmark of its observations, one map landmark per true one.
#include "amr/slam/association_scoring.hpp"

#include <cmath>
#include <limits>
#include <map>

namespace amr::slam {

int trueLandmarkOf(const localization::RangeBearingObs& z, const Pose2& x, const Pose2& sensor,
                   const std::vector<Landmark>& truth, double gate) {
  const Eigen::Vector2d m = localization::inverseRangeBearing(x, sensor, z.range, z.bearing);
  int best = -1;
  double bd = gate;
  for (const Landmark& l : truth) {
    const double d = std::hypot(l.x - m(0), l.y - m(1));
    if (d <= bd) {
      bd = d;
      best = l.id;
    }
  }
  return best;
}

AssociationScore scoreAssociation(const std::vector<ObservationRecord>& recs) {
  std::map<int, std::map<int, size_t>> votes;  // map landmark -> true landmark -> observations
  for (const auto& r : recs)
    if (r.estimated >= 0 && r.truth >= 0) ++votes[r.estimated][r.truth];
  // Majority label per map landmark, then one map landmark per true landmark (the most observed).
  std::map<int, std::pair<int, size_t>> label;  // map landmark -> (true, count)
  for (const auto& [e, v] : votes) {
    std::pair<int, size_t> b{-1, 0};
    for (const auto& [t, c] : v)
      if (c > b.second) b = {t, c};
    label[e] = b;
  }
  std::map<int, std::pair<int, size_t>> owner;  // true landmark -> (map landmark, count)
  for (const auto& [e, tc] : label) {
    auto it = owner.find(tc.first);
    if (it == owner.end() || tc.second > it->second.second) owner[tc.first] = {e, tc.second};
  }
  AssociationScore s;
  std::map<int, char> seen;
  for (const auto& r : recs) {
    if (r.estimated >= 0) seen[r.estimated] = 1;
    if (r.truth >= 0) ++s.observations;
    if (r.estimated < 0) continue;
    ++s.decided;  // clutter given a landmark counts as wrong
    if (r.truth < 0) continue;
    auto it = owner.find(r.truth);
    if (it != owner.end() && it->second.first == r.estimated) ++s.correct;
  }
  s.mapLandmarks = seen.size();
  s.duplicates = label.size() - owner.size();
  s.precision = s.decided ? double(s.correct) / double(s.decided) : 0.0;
  s.recall = s.observations ? double(s.correct) / double(s.observations) : 0.0;
  return s;
}

}  // namespace amr::slam
