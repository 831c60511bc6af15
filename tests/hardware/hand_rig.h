#pragma once
// A deterministic test rig: the Allegro driver and the emulated hand on one in-process bus,
// with a manual clock that advances only while the driver waits for frames (SteppingBus),
// so every cycle is exactly one emulated 3 ms period and timings are exact.

#include <memory>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "hardware/allegro_driver.h"
#include "hardware/allegro_emulator.h"
#include "hardware/in_process_bus.h"
#include "hardware/rt_loop.h"

namespace vsg::hardware::testing {

// The driver's view of the bus: waiting steps the emulator and advances the manual clock.
class SteppingBus final : public CanBus {
 public:
  SteppingBus(CanBus* inner, ManualClock* clock, int64_t step_ns = 250'000)
      : inner_(inner), clock_(clock), step_ns_(step_ns) {}
  void set_emulator(AllegroEmulator* emulator) { emulator_ = emulator; }

  BusStatus Send(const CanFrame& frame) noexcept override { return inner_->Send(frame); }
  BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept override {
    const int64_t end = clock_->now_ns() + timeout_ns;
    for (;;) {
      if (emulator_ != nullptr) emulator_->Step();
      const BusStatus s = inner_->Receive(frame, 0);
      if (s != BusStatus::kTimeout) return s;
      const int64_t now = clock_->now_ns();
      if (now >= end) return BusStatus::kTimeout;
      clock_->Advance(std::min(step_ns_, end - now));
    }
  }
  BusHealth health() const noexcept override { return inner_->health(); }
  const char* interface_name() const noexcept override { return inner_->interface_name(); }
  BusStatus Restart() noexcept override { return inner_->Restart(); }

 private:
  CanBus* inner_;
  ManualClock* clock_;
  int64_t step_ns_;
  AllegroEmulator* emulator_ = nullptr;
};

// One frame seen on the wire, with the manual time it was sent.
struct WireFrame {
  CanFrame frame;
  int64_t t_ns;
};

inline const model::Hand& AllegroHand() {
  static const datasets::LoadedHand loaded = datasets::LoadHand("allegro-v4");
  return loaded.hand;
}

struct RigOptions {
  AllegroDriverConfig driver;
  ModelAllegroPlantConfig plant;
  AllegroEmulatorConfig emulator;
  uint64_t seed = 1;
  bool record_wire = true;
};

// Plant and driver share the model parameters so that the observer's model is exact.
inline RigOptions DefaultRigOptions() {
  RigOptions o;
  o.plant.rotor_inertia_kg_m2 = 1e-4;
  o.plant.viscous_friction_N_m_s_per_rad = 0.01;
  o.driver.observer.rotor_inertia_kg_m2 = o.plant.rotor_inertia_kg_m2;
  o.driver.observer.viscous_friction_N_m_s_per_rad = o.plant.viscous_friction_N_m_s_per_rad;
  // A relaxed pose inside every joint's limits.
  const double pose[4] = {0.0, 0.4, 0.4, 0.4};
  for (int f = 0; f < 3; ++f) {
    for (int j = 0; j < 4; ++j) o.plant.initial_q_rad[4 * f + j] = pose[j];
  }
  o.plant.initial_q_rad[12] = 0.8;
  o.plant.initial_q_rad[13] = 0.3;
  o.plant.initial_q_rad[14] = 0.3;
  o.plant.initial_q_rad[15] = 0.3;
  return o;
}

class HandRig {
 public:
  explicit HandRig(RigOptions o = DefaultRigOptions())
      : options_(std::move(o)),
        clock_(1'000'000'000),
        bus_(InProcessBusOptions{4096, options_.seed, &clock_}),
        host_node_(bus_.Open("can0")),
        hand_node_(bus_.Open("can0")),
        stepping_(host_node_.get(), &clock_),
        plant_(AllegroHand(), options_.plant),
        emulator_(hand_node_.get(), &plant_, options_.emulator, &clock_),
        driver_(std::make_unique<AllegroDriver>(
            &stepping_, AllegroHand(), options_.driver, &clock_,
            [this](const std::string& line) { log_.push_back(line); })) {
    stepping_.set_emulator(&emulator_);
    if (options_.record_wire) {
      bus_.SetTap([this](const CanFrame& f) { wire_.push_back({f, clock_.now_ns()}); });
    }
  }

  // Configure + Activate; asserts success.
  bool Start() {
    const LifecycleResult c = driver_->Configure();
    if (!c.ok) {
      last_error_ = c.message;
      return false;
    }
    const LifecycleResult a = driver_->Activate();
    last_error_ = a.message;
    return a.ok;
  }

  // One cycle: Read, hold controller, Write. Returns the Read status.
  executor::HandIoStatus Cycle() {
    const executor::HandIoStatus s = driver_->Read(&state_);
    if (s == executor::HandIoStatus::kOk) {
      if (!hold_.Update(state_, &tau_)) tau_.setZero();
      (void)driver_->Write(tau_);
    }
    return s;
  }

  AllegroDriver& driver() { return *driver_; }
  AllegroEmulator& emulator() { return emulator_; }
  ModelAllegroPlant& plant() { return plant_; }
  InProcessBus& bus() { return bus_; }
  ManualClock& clock() { return clock_; }
  const executor::HandState& state() const { return state_; }
  HoldController& hold() { return hold_; }
  const std::vector<WireFrame>& wire() const { return wire_; }
  std::vector<WireFrame>& wire() { return wire_; }
  const std::vector<std::string>& log() const { return log_; }
  const std::string& last_error() const { return last_error_; }
  CanBus& host_node() { return *host_node_; }
  CanBus& hand_node() { return *hand_node_; }

 private:
  RigOptions options_;
  ManualClock clock_;
  InProcessBus bus_;
  std::unique_ptr<CanBus> host_node_;
  std::unique_ptr<CanBus> hand_node_;
  SteppingBus stepping_;
  ModelAllegroPlant plant_;
  AllegroEmulator emulator_;
  std::vector<WireFrame> wire_;
  std::vector<std::string> log_;
  std::unique_ptr<AllegroDriver> driver_;
  HoldController hold_{AllegroHand()};
  executor::HandState state_ = executor::MakeHandState(16, model::TorqueSensing::kExternalEstimate);
  model::HandVector tau_ = model::HandVector::Zero(16);
  std::string last_error_;
};

}  // namespace vsg::hardware::testing
