// The AX-12 (AX-12, AX-12+, AX-12A) control table and the AX-S1 sensor module's, as in
// ROBOTIS's manuals, and the unit conversions of the AX-12's position, speed, load and voltage.
#pragma once

#include <cstdint>

namespace skygraph::dynamixel {

struct Field {
  std::uint8_t address;
  std::uint8_t size;  // bytes, little-endian
};

namespace ax12 {
constexpr std::uint16_t kModelNumber = 12;
// EEPROM
constexpr Field kModel{0, 2};
constexpr Field kFirmware{2, 1};
constexpr Field kId{3, 1};
constexpr Field kBaudRate{4, 1};
constexpr Field kReturnDelayTime{5, 1};
constexpr Field kCwAngleLimit{6, 2};
constexpr Field kCcwAngleLimit{8, 2};
constexpr Field kHighestLimitTemperature{11, 1};
constexpr Field kLowestLimitVoltage{12, 1};
constexpr Field kHighestLimitVoltage{13, 1};
constexpr Field kMaxTorque{14, 2};
constexpr Field kStatusReturnLevel{16, 1};
constexpr Field kAlarmLed{17, 1};
constexpr Field kAlarmShutdown{18, 1};
// RAM
constexpr Field kTorqueEnable{24, 1};
constexpr Field kLed{25, 1};
constexpr Field kCwComplianceMargin{26, 1};
constexpr Field kCcwComplianceMargin{27, 1};
constexpr Field kCwComplianceSlope{28, 1};
constexpr Field kCcwComplianceSlope{29, 1};
constexpr Field kGoalPosition{30, 2};
constexpr Field kMovingSpeed{32, 2};
constexpr Field kTorqueLimit{34, 2};
constexpr Field kPresentPosition{36, 2};
constexpr Field kPresentSpeed{38, 2};
constexpr Field kPresentLoad{40, 2};
constexpr Field kPresentVoltage{42, 1};
constexpr Field kPresentTemperature{43, 1};
constexpr Field kRegistered{44, 1};
constexpr Field kMoving{46, 1};
constexpr Field kLock{47, 1};
constexpr Field kPunch{48, 2};
constexpr std::uint8_t kTableSize = 50;

// Position: 0..1023 over 300 degrees, 512 = 0 rad (the horn's centre).
constexpr int kPositionMax = 1023;
constexpr int kPositionCentre = 512;
constexpr double kDegreesPerStep = 300.0 / 1023.0;
// Moving speed and present speed: about 0.111 rpm per step (1023: 114 rpm); a moving speed of
// 0 means "as fast as the motor goes", uncontrolled.
constexpr double kRpmPerStep = 0.111;
// Present speed and load: bit 10 is the direction (set: clockwise), bits 0-9 the magnitude.
constexpr int kDirectionBit = 1 << 10;
}  // namespace ax12

namespace axs1 {
constexpr std::uint16_t kModelNumber = 13;
constexpr std::uint8_t kDefaultId = 100;
constexpr Field kModel{0, 2};
constexpr Field kId{3, 1};
// The three IR distance sensors ("IR Left/Center/Right Fire Data"): 0..255, larger when closer.
constexpr Field kIrLeft{26, 1};
constexpr Field kIrCenter{27, 1};
constexpr Field kIrRight{28, 1};
constexpr Field kObstacleDetected{32, 1};
constexpr Field kPresentVoltage{42, 1};
constexpr Field kPresentTemperature{43, 1};
constexpr std::uint8_t kTableSize = 50;
}  // namespace axs1

// Radians to a goal position, clamped to 0..1023; `clamped` (if given) says whether it was.
int positionFromRadians(double rad, bool* clamped = nullptr);
double radiansFromPosition(int position);  // position clamped to 0..1023 first

// rad/s to a moving speed 1..1023 (never 0, which would mean "uncontrolled").
int movingSpeedFromRadPerSec(double rad_per_s);
double radPerSecFromMovingSpeed(int speed);  // 0 reads as the top speed, 1023 steps
// Present speed (bit 10: clockwise, negative) to rad/s, and back.
double radPerSecFromPresentSpeed(int value);
int presentSpeedFromRadPerSec(double rad_per_s);
// Present load (bit 10: clockwise, negative) to a fraction of the maximum torque, -1..1.
double loadFromPresentLoad(int value);
int presentLoadFromLoad(double fraction);
// Present voltage is ten times the volts.
inline double voltsFromPresentVoltage(int value) {
  return value / 10.0;
}

// The AX-S1's IR reading is a brightness, not a distance. This driver and the simulator share
// one stated model, reading = 255 * (kIrSaturationDistance / d)^2 clamped to 0..255, so that
// distances survive the round trip; a real sensor needs its own calibration.
constexpr double kIrSaturationDistance = 0.05;  // metres
int irReadingFromDistance(double metres);
double distanceFromIrReading(int reading);  // a reading of 0 gives infinity

}  // namespace skygraph::dynamixel
