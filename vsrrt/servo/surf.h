#pragma once
// SURF (Speeded-Up Robust Features, Bay, Ess, Tuytelaars and Van Gool, ECCV 2006 / CVIU 2008), written
// here because Debian's OpenCV ships without xfeatures2d. A cv::Feature2D, so OpenCV's matchers take it.

#include <vector>

#include <opencv2/features2d.hpp>

#include "vsrrt/servo/integral_image.h"

namespace vsrrt {

/// Parameters of the SURF detector and descriptor; the defaults are the paper's.
struct SurfParams {
  /// Keep blobs whose box-Hessian determinant Dxx Dyy - (0.9 Dxy)^2 exceeds this. Units: intensities
  /// 0..255, each box-filter response (Dxx, Dyy, Dxy) divided by the filter's whole area (side^2), as Bay
  /// et al. 2008 normalise them; so [intensity^2], scale-normalised (a Gaussian blob of peak A and any
  /// sigma gives ~A^2/32). Other implementations scale differently: OpenSURF works on intensities 0..1
  /// (its 0.0004 is 0.0004 * 255^2 = 26 here); OpenCV's xfeatures2d SURF divides each lobe by its own
  /// area, so its Dxx is 9l / (2l - 1) times ours (5.4x at the 9x9 filter, l = 3; 4.5x for large l) and
  /// its Dxy 9x ours: for blob-like points its hessianThreshold T is about T / 29 (9x9) to T / 20 here.
  double hessian_threshold = 100;
  int n_octaves = 4;        ///< Octaves (filter sizes 9..27, 15..51, 27..99, ...); @pre >= 1.
  int n_octave_layers = 2;  ///< Scales per octave searched for maxima (filters per octave = this + 2); @pre >= 1.
  bool extended = false;    ///< 128-value descriptor (sums split by the sign of the other derivative).
  bool upright = false;     ///< U-SURF: no orientation, angle 0, for cameras that do not roll.
  int max_features = 0;     ///< Keep the N strongest keypoints (by response) before describing; 0 = all.
  /// Work on the image upsampled 2x (bilinear), as Lowe's SIFT does: scales from s = 0.6 input px, which
  /// small images need; keypoints are still reported in input pixels. About 4x the work.
  bool upsample = false;
  /// Also upsample (as `upsample`) every image whose longer side is below this [px]; 0 = only with
  /// `upsample`. The default, 640 (VGA width), upsamples small images such as the 400x320 graffiti
  /// pair (there the 9x9 filter's s = 1.2 px is too coarse: at ratio 0.7 precision 0.93 with 119
  /// matches, upsampled 0.97 with 325) and leaves the 640x400 wrist camera at its own resolution.
  int upsample_below_px = 640;
};

/// SURF as a cv::Feature2D: detect, compute and detectAndCompute; CV_32F descriptors, NORM_L2.
/// Keypoints: pt [px] (pixel centres at integers), size = 9 s [px] where s is the SURF scale (the sigma of
/// the approximated Gaussian, 1.2 for the 9x9 filter), angle [deg] in [0, 360) measured from +x towards
/// +y (image axes, y down; 0 when upright), response = the determinant, octave = octave index, and
/// class_id = the sign of the Laplacian (trace of the Hessian): +1 (dark blob on bright) or -1.
/// A Gaussian blob of sigma sb is found at s = 0.73 sb (the box filters act like Gaussians of ~1.37 s).
/// compute() recomputes the orientation and the sign of the Laplacian of the keypoints it is given.
class Surf : public cv::Feature2D {
 public:
  /// Creates a SURF with the paper's filter pyramid (upsample_below_px at its default). @throws
  /// vsrrt::Error on a negative or non-finite threshold, n_octaves < 1, n_octave_layers < 1 or
  /// max_features < 0.
  static cv::Ptr<Surf> create(double hessian_threshold = 100, int n_octaves = 4, int n_octave_layers = 2,
                              bool extended = false, bool upright = false, int max_features = 0,
                              bool upsample = false);
  /// Creates a SURF from a parameter struct. @throws vsrrt::Error as create() does.
  static cv::Ptr<Surf> create(const SurfParams& params);

  /// Prefer create(). @throws vsrrt::Error as create() does.
  explicit Surf(const SurfParams& params);

  /// Detects (unless `use_provided_keypoints`) and describes. `image` is CV_8UC1 or CV_8UC3 (BGR);
  /// `mask` (optional, CV_8UC1 of the image size) selects where keypoints may be.
  /// @throws vsrrt::Error on an empty image or another type.
  void detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                        cv::OutputArray descriptors, bool use_provided_keypoints = false) override;

  int descriptorSize() const override { return params_.extended ? 128 : 64; }  ///< 64, or 128 extended.
  int descriptorType() const override { return CV_32F; }                        ///< CV_32F.
  int defaultNorm() const override { return cv::NORM_L2; }                      ///< NORM_L2.
  cv::String getDefaultName() const override { return "vsrrt.SURF"; }           ///< "vsrrt.SURF".
  bool empty() const override { return false; }                                 ///< Never empty.

  const SurfParams& params() const { return params_; }  ///< The parameters in use.

  /// Detects keypoints (with orientation and Laplacian sign) in an integral image, in its pixels (no
  /// upsampling here); `mask` (CV_8UC1 of the integral's image size) may be null.
  std::vector<cv::KeyPoint> Detect(const IntegralImage& integral, const cv::Mat* mask = nullptr) const;
  /// Orients (unless upright) and describes keypoints in place; rows of `descriptors` follow them.
  void Describe(const IntegralImage& integral, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const;

 private:
  SurfParams params_;
};

/// Building blocks of SURF, public so that tests can check each against a naive computation.
namespace surf_detail {

/// Relative weight of Dxy in the determinant (the paper's 0.9).
inline constexpr float kDxyWeight = 0.9f;

/// Side length [px] of the filter of layer `layer` in octave `octave` (0-based): 3 (2^(o+1) (layer+1) + 1),
/// i.e. 9, 15, 21, 27 in octave 0; 15, 27, 39, 51 in octave 1; ...
int FilterSize(int octave, int layer);

/// Box-filter approximations of the second derivatives at a pixel, each divided by the filter area.
struct BoxHessian {
  float dxx = 0, dyy = 0, dxy = 0;  ///< Second derivatives (box sums over the filter area).
  /// Determinant of the approximated Hessian: dxx dyy - (0.9 dxy)^2.
  float det() const { return dxx * dyy - (kDxyWeight * dxy) * (kDxyWeight * dxy); }
  /// Trace of the approximated Hessian (the Laplacian).
  float trace() const { return dxx + dyy; }
};

/// The box Hessian of lobe size `lobe` (filter side 3 lobe) centred on pixel (x, y).
/// @pre the filter lies inside the image: (3 lobe - 1) / 2 <= x <= width - 1 - (3 lobe - 1) / 2, same for y.
BoxHessian BoxHessianAt(const IntegralImage& integral, int x, int y, int lobe);

/// Determinant of the box Hessian sampled every `step` pixels; zero where the filter leaves the image.
struct ResponseLayer {
  int filter_size = 0;  ///< Filter side [px].
  int step = 1;         ///< Sampling step [px]: sample (c, r) is pixel (c step, r step).
  int cols = 0, rows = 0;  ///< Samples per row and column.
  int c_begin = 0, c_end = 0, r_begin = 0, r_end = 0;  ///< Samples [begin, end) where the filter fits.
  std::vector<float> det;  ///< rows x cols, row-major.
  float at(int c, int r) const { return det[std::size_t(r) * cols + c]; }  ///< Sample (c, r).
  /// Sets the geometry for an image size, filter and step and zeroes the samples.
  void Reset(int width, int height, int filter_size, int step);
};

/// Largest offset (in samples / layers) the quadratic fit may move a maximum; farther ones are dropped.
/// 0.5: beyond it the interpolated extremum lies nearer another sample than the one detected, and the
/// fit is no longer an interpolation between that sample and its neighbours (Brown and Lowe 2002, whose
/// fit Bay et al. 2008 use; OpenSURF drops such points too; OpenCV's SURF accepts up to 1).
inline constexpr double kMaxRefineOffset = 0.5;

/// Fills `layer` (already Reset) with determinants computed from the integral image.
void ComputeResponseLayer(const IntegralImage& integral, ResponseLayer& layer);

/// Dominant orientation [rad] in (-pi, pi] at (x, y) [px] and scale s [px]: Haar responses of side 4s on a
/// grid of step s within radius 6s, Gaussian weighted (sigma 2s), longest sum in a sliding pi/3 window.
float Orientation(const IntegralImage& integral, float x, float y, float scale);

/// Sign of the trace of the box Hessian at scale s [px] around (x, y): +1 or -1 (+1 when the filter does
/// not fit the image).
int LaplacianSign(const IntegralImage& integral, float x, float y, float scale);

/// The descriptor (64, or 128 when `extended`) of the square of side 20s [px] at (x, y) rotated by
/// `angle` [rad]: 4x4 subregions of 5x5 Haar samples (side 2s), Gaussian weighted (sigma 3.3s); per
/// subregion (row-major) the sums in the rotated frame in Bay et al.'s order dx, dy, |dx|, |dy| (extended:
/// those four over samples with dy < 0 for the dx sums and dx < 0 for the dy sums, then the four over the
/// rest); normalised to unit length. Haar boxes leaving the image count 0.
void Descriptor(const IntegralImage& integral, float x, float y, float scale, float angle, bool extended,
                float* out);

}  // namespace surf_detail
}  // namespace vsrrt
