// The hand side of the two-process test: an emulated Allegro (a scripted plant, or with
// --plant model the rigid-body model of the built-in Allegro URDF) on a raw CAN socket for
// --duration seconds. Exit 0 only if nobody wrote the hand's configuration, no torque arrived
// with servo off, no command exceeded a PWM cap, and the servo is off at the end.

#include <cstdlib>
#include <iostream>
#include <string>

#include "datasets/catalogue.h"
#include "hardware/allegro_emulator.h"
#include "hardware/socketcan_bus.h"

using namespace vsg::hardware;

int main(int argc, char** argv) {
  std::string iface = "vcan0";
  double duration_s = 4.0;
  std::string plant_kind = "scripted";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--interface") iface = argv[i + 1];
    else if (a == "--duration") duration_s = std::atof(argv[i + 1]);
    else if (a == "--plant") plant_kind = argv[i + 1];
    else {
      std::cerr << "usage: " << argv[0]
                << " [--interface vcan0] [--duration s] [--plant scripted|model]\n";
      return 2;
    }
  }
  try {
    const auto hand = vsg::datasets::LoadHand("allegro-v4");
    SocketCanOptions so;
    so.interface_name = iface;
    SocketCanBus bus(so);
    ModelAllegroPlantConfig pc;
    const double pose[4] = {0.0, 0.4, 0.4, 0.4};
    for (int b = 0; b < 12; ++b) pc.initial_q_rad[b] = pose[b % 4];
    pc.initial_q_rad[12] = 0.8;
    // The scripted plant by default: under software emulation (qemu TCG) the rigid-body
    // model costs too much per step to keep up with 333 Hz on a loaded host.
    ModelAllegroPlant model_plant(hand.hand, pc);
    ScriptedAllegroPlant scripted_plant(pc.initial_q_rad);
    AllegroPlant* plant = plant_kind == "model" ? static_cast<AllegroPlant*>(&model_plant)
                                                : &scripted_plant;
    AllegroEmulatorConfig ec;
    ec.substep_s = 0.001;
    AllegroEmulator emulator(&bus, plant, ec);
    emulator.Run(duration_s);
    const AllegroEmulatorStats& s = emulator.stats();
    const AllegroPwmCaps caps;
    bool over = false;
    for (int b = 0; b < kAllegroJoints; ++b) over = over || s.max_abs_pwm[b] > caps.counts[b];
    std::cout << "emulator: " << s.position_sets << " position sets, " << s.torque_frames
              << " torque frames, servo on " << s.servo_on << " / off " << s.servo_off
              << ", config writes " << s.config_writes << ", torque with servo off "
              << s.torque_while_servo_off << ", bad frames " << s.bad_frames << "\n";
    const bool ok = s.config_writes == 0 && s.torque_while_servo_off == 0 && !over &&
                    !emulator.servo_on() && s.servo_on > 0 && s.torque_frames > 0;
    std::cout << (ok ? "emulator: PASS\n" : "emulator: FAIL\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "emulator: " << e.what() << "\n";
    return 1;
  }
}
