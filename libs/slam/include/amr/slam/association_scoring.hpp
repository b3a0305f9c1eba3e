#pragma once
// Scoring a SLAM run's data association against ground truth: which true landmark each observation came from
// (its id when the log has ids, otherwise the true landmark nearest to the measurement seen from the true pose),
// and which true landmark each map landmark stands for.
#include <vector>

#include "amr/core/landmark.hpp"
#include "amr/core/pose2.hpp"
#include "amr/localization/landmark_model.hpp"

namespace amr::slam {

struct ObservationRecord {
  int truth = -1;     ///< true landmark id (-1: none / unknown)
  int estimated = -1; ///< id of the map landmark it was fused into or started (-1: none)
};

/// The true landmark an observation (range, bearing from `sensor` on the robot at true pose x) came from: the
/// nearest true landmark to the measured point, if within `gate` metres; -1 otherwise.
int trueLandmarkOf(const localization::RangeBearingObs& z, const Pose2& x, const Pose2& sensor,
                   const std::vector<Landmark>& truth, double gate);

struct AssociationScore {
  size_t observations = 0;  ///< with a true landmark
  size_t decided = 0;       ///< given a map landmark (fused or started), clutter included
  size_t correct = 0;       ///< ... whose map landmark stands for the observation's true landmark
  double precision = 0, recall = 0;
  size_t mapLandmarks = 0, duplicates = 0;  ///< map landmarks; those standing for a true landmark already taken
};

/// Each map landmark stands for the true landmark most of its observations came from; a true landmark is stood
/// for by one map landmark only (the one with most such observations; the others are duplicates and their
/// observations count as wrong). precision = correct / decided, recall = correct / observations.
AssociationScore scoreAssociation(const std::vector<ObservationRecord>& records);

}  // namespace amr::slam
