// The recorded elevation read over the distance driven (diagnose/elevation_over_distance.hpp),
// against answers worked out by hand: a road's own elevation comes back as it was, a map's that
// moves while the car stands still moves no more, and the net rise is kept.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "diagnose/elevation_over_distance.hpp"

namespace {

using lever::diagnose::elevation_over_distance;

struct Trip {
  std::vector<double> time, speed, z;
};

// 10 Hz: at rest for `rest` seconds, then 10 m/s; the elevation a map gives, linear in time.
Trip stop_then_drive(double rest, double seconds) {
  Trip trip;
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) {
    const double t = k * 0.1;
    trip.time.push_back(t);
    trip.speed.push_back(t < rest ? 0.0 : 10.0);
    trip.z.push_back(500.0 + 0.02 * t);
  }
  return trip;
}

TEST(ElevationOverDistance, AMapsElevationStaysPutWhileTheCarStands) {
  const Trip trip = stop_then_drive(50.0, 150.0);  // 1000 m driven, the map climbs 3 m
  const std::vector<double> z = elevation_over_distance(trip.time, trip.speed, trip.z, 100.0);
  for (std::size_t k = 0; k < 500; ++k) EXPECT_DOUBLE_EQ(z[k], 500.0) << trip.time[k];  // at rest: where it started
  EXPECT_NEAR(z.back(), trip.z.back(), 1e-9);  // the net rise, 3 m, kept
  // driving, the 3 m are spread over the 1000 m: the first 100 m node is reached at 60 s, where
  // the map reads 501.2 m (the 1 m it moved during the stop is climbed over the first 100 m)
  EXPECT_NEAR(z[600], 501.2, 1e-9);
  EXPECT_NEAR(z[1000], 502.0, 1e-9);  // 500 m on
}

TEST(ElevationOverDistance, ARoadsOwnElevationComesBackAsItWas) {
  // a 30 m hill over 1 km of road, driven at a speed that varies; the elevation is the road's
  Trip trip;
  double s = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 0.1, v = 12.0 + 6.0 * std::sin(t / 30.0);
    if (k) s += 0.5 * (v + trip.speed.back()) * 0.1;
    trip.time.push_back(t);
    trip.speed.push_back(v);
    trip.z.push_back(500.0 + 15.0 * (1.0 - std::cos(2.0 * M_PI * s / 1000.0)));
  }
  const std::vector<double> z = elevation_over_distance(trip.time, trip.speed, trip.z, 20.0);
  // piecewise linear through nodes 20 m apart: off by at most (20 m)^2/8 times the curvature's peak
  const double bound = 20.0 * 20.0 / 8.0 * 15.0 * std::pow(2.0 * M_PI / 1000.0, 2);
  for (std::size_t k = 0; k < z.size(); k += 37) EXPECT_NEAR(z[k], trip.z[k], bound * 1.01 + 1e-9) << trip.time[k];
}

TEST(ElevationOverDistance, GapsAreBridgedAndAZeroStepKeepsTheElevation) {
  Trip trip = stop_then_drive(0.0, 20.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 50; k < 80; ++k) trip.z[k] = nan;
  const std::vector<double> z = elevation_over_distance(trip.time, trip.speed, trip.z, 50.0);
  for (double v : z) EXPECT_FALSE(std::isnan(v));
  EXPECT_NEAR(z[100], trip.z[100], 1e-9);  // at a node (100 m, 10 s): the elevation then
  EXPECT_EQ(elevation_over_distance(trip.time, trip.speed, trip.z, 0.0).size(), trip.z.size());
  EXPECT_TRUE(std::isnan(elevation_over_distance(trip.time, trip.speed, trip.z, 0.0)[60]));
}

}  // namespace
