#include "drivers/dynamixel/control_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace skygraph::dynamixel {

namespace {
constexpr double kRadPerSecPerStep = ax12::kRpmPerStep * 2 * std::numbers::pi / 60;

// Magnitude in bits 0-9, bit 10 set for clockwise (negative).
double signedFromDirectionBit(int value) {
  const int magnitude = value & (ax12::kDirectionBit - 1);
  return (value & ax12::kDirectionBit) ? -magnitude : magnitude;
}

int directionBitFromSigned(double steps) {
  const int magnitude = std::min(1023, static_cast<int>(std::lround(std::fabs(steps))));
  return steps < 0 && magnitude > 0 ? magnitude | ax12::kDirectionBit : magnitude;
}
}  // namespace

int positionFromRadians(double rad, bool* clamped) {
  const double steps =
      ax12::kPositionCentre + rad * 180.0 / std::numbers::pi / ax12::kDegreesPerStep;
  // NaN fails both comparisons and is clamped (to the centre) too.
  const bool out = !(steps > -0.5 && steps < ax12::kPositionMax + 0.5);
  if (clamped) *clamped = out;
  if (std::isnan(steps)) return ax12::kPositionCentre;
  return static_cast<int>(std::lround(std::clamp(steps, 0.0, double{ax12::kPositionMax})));
}

double radiansFromPosition(int position) {
  const int p = std::clamp(position, 0, ax12::kPositionMax);
  return (p - ax12::kPositionCentre) * ax12::kDegreesPerStep * std::numbers::pi / 180.0;
}

int movingSpeedFromRadPerSec(double rad_per_s) {
  if (!(rad_per_s > 0)) return 1;
  const double steps = rad_per_s / kRadPerSecPerStep;
  return static_cast<int>(std::clamp(std::lround(std::min(steps, 1e6)), 1L, 1023L));
}

double radPerSecFromMovingSpeed(int speed) {
  const int s = speed <= 0 ? 1023 : std::min(speed, 1023);
  return s * kRadPerSecPerStep;
}

double radPerSecFromPresentSpeed(int value) {
  // Bit 10 set turns clockwise, which is toward smaller positions: a negative angle rate.
  return signedFromDirectionBit(value) * kRadPerSecPerStep;
}

int presentSpeedFromRadPerSec(double rad_per_s) {
  return directionBitFromSigned(rad_per_s / kRadPerSecPerStep);
}

double loadFromPresentLoad(int value) {
  return signedFromDirectionBit(value) / 1023.0;
}

int presentLoadFromLoad(double fraction) {
  return directionBitFromSigned(std::clamp(fraction, -1.0, 1.0) * 1023.0);
}

int irReadingFromDistance(double metres) {
  if (!(metres > 0)) return 255;
  const double r = 255.0 * std::pow(kIrSaturationDistance / metres, 2);
  return static_cast<int>(std::clamp(std::lround(std::min(r, 1e6)), 0L, 255L));
}

double distanceFromIrReading(int reading) {
  if (reading <= 0) return std::numeric_limits<double>::infinity();
  return kIrSaturationDistance * std::sqrt(255.0 / std::min(reading, 255));
}

}  // namespace skygraph::dynamixel
