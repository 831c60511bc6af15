#include "hardware/rt_supervisor.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <thread>

#include "hardware/clock.h"

namespace vsg::hardware {
namespace internal {
namespace {

// "STEP: message" unless the message already names its step.
std::string Step(const char* step, const std::string& message) {
  const std::string prefix = std::string(step) + ": ";
  return message.rfind(prefix, 0) == 0 ? message : prefix + message;
}

struct Attempt {
  std::unique_ptr<HandLink> link;
  std::string error;  // why it failed, "" on success
};

// Connect → Configure → Activate, logging each step; a failure closes what was opened.
Attempt TryStart(const ConnectFn& connect, const std::function<void(const std::string&)>& log) {
  Attempt a;
  std::string why;
  try {
    a.link = connect(&why);
  } catch (const std::exception& e) {
    why = e.what();
    a.link.reset();
  }
  if (a.link == nullptr || a.link->driver == nullptr) {
    a.error = "connect: " + (why.empty() ? std::string("no connection") : why);
    a.link.reset();
    return a;
  }
  const LifecycleResult c = a.link->driver->Configure();
  if (log) log(Step("configure", c.message));
  if (!c.ok) {
    a.error = c.message;
    a.link.reset();
    return a;
  }
  const LifecycleResult act = a.link->driver->Activate();
  if (log) log(Step("activate", act.message));
  if (!act.ok) {
    a.error = act.message;
    a.link.reset();
  }
  return a;
}

bool Stopped(const std::atomic<bool>* stop) {
  return stop != nullptr && stop->load(std::memory_order_acquire);
}

// Sleeps `seconds`, waking early when *stop is raised.
void SleepUnlessStopped(double seconds, const std::atomic<bool>* stop) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::nanoseconds(static_cast<int64_t>(seconds * 1e9));
  while (!Stopped(stop) && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace
}  // namespace internal

void ReconnectConfig::Validate() const {
  if (max_reconnects < 0) {
    throw std::invalid_argument("ReconnectConfig.max_reconnects = " +
                                std::to_string(max_reconnects) + ": must be ≥ 0");
  }
  if (!std::isfinite(retry_period_s) || retry_period_s <= 0.0) {
    throw std::invalid_argument("ReconnectConfig.retry_period_s must be finite and > 0");
  }
  if (!std::isfinite(reconnect_timeout_s) || reconnect_timeout_s <= 0.0) {
    throw std::invalid_argument("ReconnectConfig.reconnect_timeout_s must be finite and > 0");
  }
}

SupervisedReport RunSupervised(const ConnectFn& connect, const ControllerFn& controller,
                               const RtLoopConfig& config, const ReconnectConfig& reconnect,
                               const std::atomic<bool>* stop,
                               const std::function<void(const std::string&)>& log) {
  config.Validate();
  reconnect.Validate();
  if (!connect || !controller) {
    throw std::invalid_argument("RunSupervised: connect and controller must be set");
  }
  SupervisedReport report;
  const Clock& clock = DefaultMonotonicClock();
  const int64_t start_ns = clock.now_ns();
  auto elapsed_s = [&] { return (clock.now_ns() - start_ns) * 1e-9; };
  std::string last_fault;  // the fault the session is reconnecting after

  for (int run = 0;; ++run) {
    // (Re)connect: one attempt for the first run without a reconnect policy; otherwise retry
    // every retry_period_s until the hand is back or reconnect_timeout_s passed.
    internal::Attempt a = internal::TryStart(connect, log);
    const int64_t wait_start = clock.now_ns();
    while (a.link == nullptr && reconnect.max_reconnects > 0 && !internal::Stopped(stop) &&
           (clock.now_ns() - wait_start) * 1e-9 < reconnect.reconnect_timeout_s) {
      ++report.failed_attempts;
      if (log) log("not connected (" + a.error + "); retrying");
      internal::SleepUnlessStopped(reconnect.retry_period_s, stop);
      if (internal::Stopped(stop)) break;
      a = internal::TryStart(connect, log);
    }
    if (a.link == nullptr) {
      if (!a.error.empty()) ++report.failed_attempts;
      if (internal::Stopped(stop)) {
        report.stop_reason = "stop requested (signal)";
      } else if (run == 0 && reconnect.max_reconnects == 0) {
        report.stop_reason = a.error;
      } else {
        char b[64];
        std::snprintf(b, sizeof b, " within %.1f s", reconnect.reconnect_timeout_s);
        report.stop_reason = (run == 0 ? std::string("no connection") + b
                                       : "not reconnected" + std::string(b) + " after: " +
                                             last_fault) +
                             " (last attempt: " + a.error + ")";
      }
      return report;
    }
    if (run == 0) report.started = true;

    RtLoopConfig c = config;
    if (config.duration_s > 0.0) {
      c.duration_s = config.duration_s - elapsed_s();
      if (c.duration_s <= 0.0) {
        report.stop_reason = "duration reached";
        return report;  // the link closes (servo off) as it goes
      }
    }
    CycleController* ctl = controller(run);
    if (ctl == nullptr) throw std::invalid_argument("RunSupervised: no controller for the run");
    report.runs.push_back(RunRtLoop(a.link->driver.get(), ctl, c, stop));
    const RtLoopReport& r = report.runs.back();
    report.stop_reason = r.stop_reason;
    report.fault = r.fault;
    if (log) log(FormatRtLoopReport(r));
    const bool communication = r.fault == executor::HandFault::kCommunication;
    if (!communication || internal::Stopped(stop)) return report;
    if (report.reconnects >= reconnect.max_reconnects) {
      if (reconnect.max_reconnects > 0) {
        report.stop_reason += " (reconnect limit " + std::to_string(reconnect.max_reconnects) +
                              " reached)";
      }
      return report;
    }
    ++report.reconnects;
    last_fault = r.stop_reason;
    a.link.reset();  // closed by RunRtLoop; the sockets close here
    if (log) {
      log("reconnect " + std::to_string(report.reconnects) + " of " +
          std::to_string(reconnect.max_reconnects) + " after: " + r.stop_reason +
          " (the hand was stopped: zero torque, servo off; the lifecycle runs again)");
    }
  }
}

}  // namespace vsg::hardware
