// OpenCV 4.6, core + imgproc + imgcodecs only (docs/BUILDING.md, pitfall 10: never ${OpenCV_LIBS}).
// Depth images travel as 16-bit PNG in millimetres: the round trip must be lossless and keep the
// type; distanceTransform must be the exact Euclidean one with DIST_MASK_PRECISE.
#include "core/core.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {

TEST(OpenCv, SixteenBitDepthPngRoundTripIsLossless) {
  symgrasp::StreamKey key;
  key.seed = 2015;
  key.experiment = "test_stack";
  key.stage = "opencv_depth";
  symgrasp::RandomStream rng(key);
  cv::Mat depth_mm(480, 640, CV_16UC1);
  for (int v = 0; v < depth_mm.rows; ++v)
    for (int u = 0; u < depth_mm.cols; ++u)
      depth_mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(rng.uniform_int(65536));
  depth_mm.at<std::uint16_t>(0, 0) = 0;       // "no return"
  depth_mm.at<std::uint16_t>(0, 1) = 65535;   // the largest value must survive too
  depth_mm.at<std::uint16_t>(0, 2) = 0x0102;  // byte order: PNG is big-endian

  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", depth_mm, png));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const cv::Mat decoded = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(decoded.type(), CV_16UC1);
  ASSERT_EQ(decoded.size(), depth_mm.size());
  EXPECT_EQ(cv::countNonZero(decoded != depth_mm), 0);
  EXPECT_EQ(decoded.at<std::uint16_t>(0, 2), 0x0102);
}

TEST(OpenCv, DistanceTransformIsEuclidean) {
  cv::Mat mask(40, 50, CV_8UC1, cv::Scalar(255));
  const int zero_row = 20, zero_col = 25;
  mask.at<std::uint8_t>(zero_row, zero_col) = 0;
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  ASSERT_EQ(dist.type(), CV_32FC1);
  EXPECT_EQ(dist.at<float>(zero_row, zero_col), 0.0f);
  EXPECT_NEAR(dist.at<float>(zero_row + 4, zero_col + 3), 5.0f, 0.01f);  // 3-4-5
  EXPECT_NEAR(dist.at<float>(zero_row - 3, zero_col - 4), 5.0f, 0.01f);
  EXPECT_NEAR(dist.at<float>(zero_row + 12, zero_col + 5), 13.0f, 0.01f);  // 5-12-13
  EXPECT_NEAR(dist.at<float>(zero_row, zero_col + 7), 7.0f, 0.01f);
}

}  // namespace
