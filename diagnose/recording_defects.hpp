// Defects of the recording itself, not of the model: stretches a logger filled by linear
// interpolation, channels stuck at a constant, isolated spikes, gaps in time. They are found from
// each channel's own statistics, excluded (set missing) and reported; never explained as physics.
// Rules and why: docs/diagnose.md, "Recording defects".
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "diagnose/recording.hpp"

namespace lever::diagnose {

struct RecordingDefect {
  std::string channel;  // model variable name of the column (or context name), "" for a gap in time
  std::string kind;     // "interpolated", "stuck", "spike", "gap"
  double t_start = 0, t_end = 0;  // [s], the span excluded (for a gap: the two samples around it)
  std::size_t samples = 0;        // samples excluded (0 for a gap: no sample is wrong, some are absent)
  std::string detail;             // one plain sentence, "constant at 388.4 V for 62.0 s while ..."
};

// Every defect of every column and context column, in time order. A column driving the model
// (`*.v_target`) is looked at for spikes only, and not at all when it copies another column.
std::vector<RecordingDefect> find_defects(const Recording& recording);

// Sets the samples each defect spans to NaN (missing) in its column or context column, and in
// every column that is a copy of it (one log column mapped to two variables: the drive and the
// measured speed). A gap excludes nothing: the samples around it are real.
void exclude_defects(Recording& recording, const std::vector<RecordingDefect>& defects);

// The lines diagnose prints for one recording: a heading naming `file` and the count, then one
// indented line per defect; "FILE: no recording defect found" when there is none.
std::string describe_defects(const std::string& file, const std::vector<RecordingDefect>& defects);

}  // namespace lever::diagnose
