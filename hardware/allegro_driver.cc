#include "hardware/allegro_driver.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace vsg::hardware {
namespace internal {
namespace {

const model::Hand& CheckAllegroHand(const model::Hand& hand, const AllegroDriverConfig& config) {
  config.Validate();
  if (hand.num_coordinates() != kAllegroJoints) {
    throw std::invalid_argument("AllegroDriver: hand '" + hand.name() + "' has " +
                                std::to_string(hand.num_coordinates()) +
                                " coordinates, an Allegro has 16");
  }
  return hand;
}

}  // namespace
}  // namespace internal

AllegroDriverConfig::AllegroDriverConfig() {
  const AllegroV4Protocol p;
  for (int b = 0; b < kAllegroJoints; ++b) joint_names.push_back(p.default_joint_name(b));
}

void AllegroDriverConfig::Validate() const {
  protocol().Validate();
  CanHandDriverConfig::Validate("AllegroDriverConfig");
  if (joint_names.size() != static_cast<size_t>(kAllegroJoints)) {
    throw std::invalid_argument("AllegroDriverConfig.joint_names: " +
                                std::to_string(joint_names.size()) +
                                " names, an Allegro has 16 joints");
  }
}

AllegroV4ProtocolConfig AllegroDriverConfig::protocol() const {
  AllegroV4ProtocolConfig p;
  p.device_id = device_id;
  p.pwm_caps = pwm_caps;
  p.torque_scaling = torque_scaling;
  return p;
}

AllegroDriver::AllegroDriver(CanBus* bus, const model::Hand& hand,
                             const AllegroDriverConfig& config, const Clock* clock,
                             std::function<void(const std::string&)> log)
    : CanHandDriver(bus, internal::CheckAllegroHand(hand, config),
                    std::make_unique<AllegroV4Protocol>(config.protocol()), config.generic(),
                    clock, std::move(log), "AllegroDriverConfig") {}

AllegroInformation AllegroDriver::information() const noexcept {
  AllegroInformation info;
  const HandIdentity& id = identity();
  info.hardware_version = static_cast<uint16_t>(id.hardware_version);
  info.firmware_version = static_cast<uint16_t>(id.firmware_version);
  info.hand_side = id.left_hand ? 1 : 0;
  info.palm_temperature_C = static_cast<int8_t>(id.board_temperature_C);
  return info;
}

AllegroSerial AllegroDriver::serial() const noexcept {
  AllegroSerial s;
  std::copy_n(serial_bytes().begin(), s.text.size(), s.text.begin());
  return s;
}

}  // namespace vsg::hardware
