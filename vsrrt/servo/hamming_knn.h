#pragma once
// Brute-force 2-nearest-neighbour search for binary descriptors (ORB, BRISK, AKAZE's MLDB) by
// Hamming distance on 64-bit words: the same answer as cv::BFMatcher(NORM_HAMMING).knnMatch(k = 2),
// several times faster at the sizes the servo uses (1000 x 1000 descriptors).

#include <vector>

#include <opencv2/core.hpp>

namespace vsrrt {

/// For each query row, its nearest and second-nearest train rows (fewer when train has fewer rows),
/// as cv::DMatch with distance = Hamming distance [bits]; ties keep the lower train index.
/// @pre query and train are CV_8U with the same number of columns.
/// @throws vsrrt::Error when the types or widths differ.
std::vector<std::vector<cv::DMatch>> HammingKnn2(const cv::Mat& query, const cv::Mat& train);

}  // namespace vsrrt
