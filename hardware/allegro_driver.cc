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

void AllegroDriverConfig::Validate() const {
  protocol().Validate();
  generic().Validate("AllegroDriverConfig");
}

AllegroV4ProtocolConfig AllegroDriverConfig::protocol() const {
  AllegroV4ProtocolConfig p;
  p.device_id = device_id;
  p.pwm_caps = pwm_caps;
  p.torque_scaling = torque_scaling;
  return p;
}

CanHandDriverConfig AllegroDriverConfig::generic() const {
  CanHandDriverConfig c;
  c.joint_names.assign(joint_names.begin(), joint_names.end());
  c.cycle_deadline_s = cycle_deadline_s;
  c.watchdog_timeout_s = watchdog_timeout_s;
  c.info_timeout_s = info_timeout_s;
  c.startup_timeout_s = startup_timeout_s;
  c.velocity_cutoff_Hz = velocity_cutoff_Hz;
  c.observer = observer;
  c.max_plausible_speed_rad_per_s = max_plausible_speed_rad_per_s;
  c.max_temperature_C = max_temperature_C;
  c.temperature_period_ms = temperature_period_ms;
  c.status_poll_period_s = status_poll_period_s;
  c.max_consecutive_tx_failures = max_consecutive_tx_failures;
  c.max_unknown_frames_per_s = max_unknown_frames_per_s;
  c.g_H = g_H;
  return c;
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
