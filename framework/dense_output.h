// Dense output: a phase sampled from the transcription's own interpolants (framework/trajectory.h)
// rather than joined by straight lines between its points.
#pragma once

#include "framework/trajectory.h"

namespace lobatto {

// Every segment at `per_segment` equal steps and at each of its own points, in time order (a
// time shared by two segments once). At a point the samples are the point's own values; between
// points, the interpolants of the segment that contains them. A phase without segments (read
// back from a file) is returned as its points.
PhaseTrajectory dense_samples(const PhaseTrajectory& phase, int per_segment);

}  // namespace lobatto
