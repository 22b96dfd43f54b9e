// The detection curve of one effect kind (and channel set): the smallest size named in 90 % of the
// cases at least that strong, and the energy error the diagnosis leaves there.
#pragma once
#include <optional>
#include <vector>

namespace lever::concealed {

struct CurveCase {
  double size = 0;
  bool named = false;
  double moved_pct = 0;                 // the largest share of a recording's energy it moves, %
  std::optional<double> energy_after;   // the largest |held-out energy error| after, %
};

struct DetectionCurve {
  int cases = 0, named = 0;
  // The weakest size s such that of the cases at least as strong as s, >= 90 % are named (the
  // longest such run from the strongest case down); none when the strongest case is missed.
  std::optional<double> threshold;
  int at_or_above = 0;                 // cases at least as strong as the threshold
  bool whole_range = false;            // the threshold is the weakest case drawn
  double moved_pct = 0;                // what the threshold case moves, %
  std::optional<double> energy_after;  // the largest held-out energy error after over those cases, %
};

// `grows`: a larger size is the stronger effect (false for a cap).
DetectionCurve detection_curve(std::vector<CurveCase> cases, bool grows, double share = 0.9);

}  // namespace lever::concealed
