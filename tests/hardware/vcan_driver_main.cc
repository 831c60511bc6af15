// The driver side of the two-process test on a real kernel CAN bus (vcan0 inside qemu, see
// scripts/qemu-can-test.sh): configure and activate the Allegro driver on a raw socket, hold
// the pose for --duration seconds at 333 Hz, record the session in candump -l format, then
// replay the log through the codec. Exit 0 only if at least 2 s were cycled without a missed
// cycle, the driver never faulted and the recorded session ends with servo off.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include "datasets/catalogue.h"
#include "hardware/allegro_driver.h"
#include "hardware/allegro_replay.h"
#include "hardware/can_log.h"
#include "hardware/rt_loop.h"
#include "hardware/socketcan_bus.h"

using namespace vsg::hardware;

int main(int argc, char** argv) {
  std::string iface = "vcan0";
  double duration_s = 2.5;
  std::string log_path = "/tmp/vsg_driver_session.log";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--interface") iface = argv[i + 1];
    else if (a == "--duration") duration_s = std::atof(argv[i + 1]);
    else if (a == "--record") log_path = argv[i + 1];
    else {
      std::cerr << "usage: " << argv[0] << " [--interface vcan0] [--duration s] [--record log]\n";
      return 2;
    }
  }
  try {
    const auto hand = vsg::datasets::LoadHand("allegro-v4");
    SocketCanOptions so;
    so.interface_name = iface;
    const AllegroCodec codec(0);
    const auto filters = codec.HandToHostFilters();
    so.node.filters.assign(filters.begin(), filters.end());
    SocketCanBus socket(so);
    auto recorder = std::make_unique<CanRecorder>(log_path, "can0");
    RecordingBus bus(&socket, recorder.get());
    AllegroDriver driver(&bus, hand.hand, AllegroDriverConfig{}, &DefaultMonotonicClock(),
                         [](const std::string& line) { std::cout << "driver: " << line << "\n"; });
    const LifecycleResult c = driver.Configure();
    std::cout << "configure: " << c.message << "\n";
    if (!c.ok) return 1;
    const LifecycleResult a = driver.Activate();
    std::cout << "activate: " << a.message << "\n";
    if (!a.ok) return 1;
    HoldController hold(hand.hand);
    ShutdownSignals signals;
    RtLoopConfig cfg;
    cfg.duration_s = duration_s;
    const RtLoopReport r = RunRtLoop(&driver, &hold, cfg, &signals.requested());
    std::cout << "loop: " << FormatRtLoopReport(r) << "\n";
    recorder->Flush();
    recorder.reset();
    const auto records = ReadCandumpLog(log_path);
    const AllegroLogReport replay = ReplayAllegroLog(records, codec, AllegroPwmCaps{}, nullptr);
    std::cout << "replay of " << log_path << ":\n" << FormatAllegroLogReport(replay);
    bool ok = true;
    const double cycled_s = r.cycles * 0.003;
    if (cycled_s < 2.0) {
      std::cout << "FAIL: only " << cycled_s << " s of 333 Hz cycling (need 2 s)\n";
      ok = false;
    }
    if (r.missed_cycles != 0) {
      std::cout << "FAIL: " << r.missed_cycles << " missed cycles\n";
      ok = false;
    }
    if (r.stop_reason != "duration reached") {
      std::cout << "FAIL: the loop stopped early: " << r.stop_reason << "\n";
      ok = false;
    }
    if (!replay.last_command_servo_off || replay.torque_over_cap != 0) {
      std::cout << "FAIL: the recorded session does not end with servo off or has over-cap "
                   "torque\n";
      ok = false;
    }
    std::cout << (ok ? "two-process driver: PASS\n" : "two-process driver: FAIL\n");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "driver: " << e.what() << "\n";
    return 1;
  }
}
