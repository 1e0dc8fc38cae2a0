#pragma once
// Figures of a servo run, drawn with OpenCV: live images above the reference with the matches (the
// paper's Fig. 10), and the error curves over the iterations.

#include <vector>

#include "vsrrt/common/image.h"
#include "vsrrt/pipeline/servo_simulation.h"

namespace vsrrt {

/// The frames to show for a run: the first, the one nearest the middle iteration, and the last (fewer
/// when fewer were kept; none when `frames` is empty).
std::vector<ServoFrame> StartMiddleEnd(const std::vector<ServoFrame>& frames);

/// One column per frame: the live image on top (inlier matches green with their error vector towards the
/// reference position, outliers red), the reference below (the matched reference points), a caption
/// with the iteration, mean error and match count. RGB.
/// @throws vsrrt::Error when `frames` is empty or an image has another size than the reference.
ImageU8 DrawServoFrames(const std::vector<ServoFrame>& frames, const ImageU8& reference);

/// Four panels over the iterations: the mean image error [px] (log scale, the convergence threshold
/// dashed), the paper's normalized error [px^2] (log scale), and the true position [mm] and orientation
/// [deg] errors of the hand camera. Images without matches leave gaps. RGB, `width` x `height` [px].
/// @throws vsrrt::Error when the history is empty or the size is below 320 x 400.
ImageU8 DrawServoErrorCurves(const std::vector<ServoIterationRecord>& history, double convergence_threshold_px,
                             int width = 960, int height = 900);

}  // namespace vsrrt
