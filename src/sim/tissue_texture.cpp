#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/image_effects.hpp>

namespace sarpd::sim {
namespace {

/// Fractal value noise in about [-1, 1]: octaves of random grids, each twice as fine and half as
/// strong as the last, upsampled smoothly to size x size.
cv::Mat fractalNoise(cv::RNG& rng, int size, int base_cells, int octaves) {
  cv::Mat sum = cv::Mat::zeros(size, size, CV_32F);
  double amplitude = 1.0;
  double total = 0.0;
  int cells = base_cells;
  for (int o = 0; o < octaves && cells <= size; ++o) {
    cv::Mat grid(cells, cells, CV_32F);
    rng.fill(grid, cv::RNG::UNIFORM, -1.0, 1.0);
    cv::Mat up;
    cv::resize(grid, up, cv::Size(size, size), 0.0, 0.0, cv::INTER_CUBIC);
    cv::scaleAdd(up, amplitude, sum, sum);
    total += amplitude;
    amplitude *= 0.5;
    cells *= 2;
  }
  return sum / total;
}

/// One vessel: a random walk with a slowly turning heading and a tapering width, with a side
/// branch now and then (drawn into a float mask, anti-aliased).
void drawVessel(cv::Mat& mask, cv::RNG& rng, cv::Point2d p, double heading, double width,
                double length, int depth) {
  const double step = std::max(2.0, 0.004 * mask.cols);
  const int steps = std::max(2, static_cast<int>(length / step));
  double turn = 0.0;
  for (int i = 0; i < steps && width >= 0.6; ++i) {
    turn = 0.9 * turn + rng.gaussian(0.015);
    heading += turn;
    const cv::Point2d q = p + step * cv::Point2d(std::cos(heading), std::sin(heading));
    cv::line(mask, cv::Point(cvRound(p.x * 16.0), cvRound(p.y * 16.0)),
             cv::Point(cvRound(q.x * 16.0), cvRound(q.y * 16.0)), cv::Scalar(1.0),
             std::max(1, cvRound(width)), cv::LINE_AA, 4);
    p = q;
    width *= 0.995;
    if (depth < 2 && rng.uniform(0.0, 1.0) < 0.03) {
      const double side = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
      // One draw per statement, the last argument first as GCC drew them (see below).
      const double branch_length = 0.5 * length * rng.uniform(0.3, 1.0);
      const double branch_turn = side * rng.uniform(0.4, 1.1);
      drawVessel(mask, rng, p, heading + branch_turn, 0.6 * width, branch_length, depth + 1);
    }
  }
}

}  // namespace

cv::Mat makeTissueTexture(const EndoscopeLookOptions& look) {
  const int n = look.tissue_texture_px;
  cv::RNG rng(mixSeed(look.seed, 0x7155UL));
  // Brightness mottling and a second field that shifts the hue (paler, yellower patches).
  const cv::Mat shade = fractalNoise(rng, n, 4, 7);
  const cv::Mat hue = fractalNoise(rng, n, 3, 5);
  cv::Mat vessels = cv::Mat::zeros(n, n, CV_32F);
  for (int v = 0; v < look.tissue_veins; ++v) {
    // One draw per statement, in the order GCC drew them as arguments (the last first), so that
    // a seed gives the same texture with every compiler and the same as before.
    const double start_y = rng.uniform(0.0, static_cast<double>(n));
    const double start_x = rng.uniform(0.0, static_cast<double>(n));
    const double width = rng.uniform(0.8, 3.5) * n / 1024.0 + 0.8;
    const double length = rng.uniform(0.15, 0.6) * n;
    const double heading = rng.uniform(0.0, 2.0 * std::numbers::pi);
    drawVessel(vessels, rng, cv::Point2d(start_x, start_y), heading, width, length, 0);
  }
  // Vessels under a wet surface: soft edges.
  cv::GaussianBlur(vessels, vessels, cv::Size(0, 0), std::max(0.5, 1.2 * n / 1024.0));

  const Eigen::Vector3f pale(0.85F, 0.55F, 0.45F);
  const auto mottle = static_cast<float>(look.tissue_mottle);
  const auto pale_weight = static_cast<float>(look.tissue_pale_patches);
  cv::Mat out(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y) {
    const auto* s = shade.ptr<float>(y);
    const auto* h = hue.ptr<float>(y);
    const auto* m = vessels.ptr<float>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < n; ++x) {
      const float pale_mix = pale_weight * std::clamp(0.5F * h[x], 0.0F, 0.6F);
      Eigen::Vector3f c = (1.0F - pale_mix) * look.tissue_colour + pale_mix * pale;
      c *= 1.0F + mottle * s[x];
      const float vessel = std::clamp(0.8F * m[x], 0.0F, 0.8F);
      c = (1.0F - vessel) * c + vessel * look.vein_colour;
      // RGB in [0, 1] -> BGR bytes.
      for (int k = 0; k < 3; ++k)
        o[x][2 - k] = cv::saturate_cast<uchar>(255.0F * std::clamp(c[k], 0.0F, 1.0F));
    }
  }
  return out;
}

}  // namespace sarpd::sim
