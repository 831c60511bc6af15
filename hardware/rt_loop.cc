#include "hardware/rt_loop.h"

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace vsg::hardware {
namespace internal {
namespace {

std::atomic<bool> g_shutdown_requested{false};
std::atomic<int> g_shutdown_signal{0};
std::atomic<bool> g_shutdown_installed{false};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

extern "C" void OnShutdownSignal(int sig) {
  g_shutdown_signal.store(sig, std::memory_order_relaxed);
  g_shutdown_requested.store(true, std::memory_order_release);
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace
}  // namespace internal

HoldController::HoldController(const model::Hand& hand, double stiffness_N_m_per_rad,
                               double damping_N_m_s_per_rad)
    : dynamics_(hand), k_(stiffness_N_m_per_rad), d_(damping_N_m_s_per_rad) {
  if (!std::isfinite(k_) || k_ < 0.0 || !std::isfinite(d_) || d_ < 0.0) {
    throw std::invalid_argument("HoldController: stiffness " + std::to_string(k_) +
                                " and damping " + std::to_string(d_) +
                                " must be finite and ≥ 0");
  }
  target_.setZero(hand.num_coordinates());
}

bool HoldController::Update(const executor::HandState& state, model::HandVector* tau) noexcept {
  if (!state.valid || state.q.size() != target_.size() || !state.q.allFinite() ||
      !state.qd.allFinite()) {
    return false;
  }
  if (!has_target_) {
    target_ = state.q;
    has_target_ = true;
  }
  dynamics_.Update(state.q, state.qd, state.g_H, /*momentum=*/false, /*mass_matrix=*/false);
  *tau = -dynamics_.tau_g() + k_ * (target_ - state.q) - d_ * state.qd;
  return tau->allFinite();
}

void RtLoopConfig::Validate() const {
  if (!std::isfinite(duration_s) || duration_s < 0.0) {
    throw std::invalid_argument("RtLoopConfig.duration_s must be finite and ≥ 0");
  }
  if (priority < 1 || priority > 99) {
    throw std::invalid_argument("RtLoopConfig.priority = " + std::to_string(priority) +
                                ": SCHED_FIFO priorities are 1..99");
  }
  if (!std::isfinite(diagnostics_period_s) || diagnostics_period_s <= 0.0) {
    throw std::invalid_argument("RtLoopConfig.diagnostics_period_s must be finite and > 0");
  }
  if (!std::isfinite(missed_period_factor) || missed_period_factor <= 1.0) {
    throw std::invalid_argument("RtLoopConfig.missed_period_factor must be finite and > 1");
  }
}

std::string FormatRtLoopReport(const RtLoopReport& r) {
  char b[512];
  std::snprintf(b, sizeof b,
                "cycles %llu in %.3f s, missed %llu; period mean %.3f ms, jitter %.1f us (std), "
                "max %.3f ms; latency frame in -> torque out p50 %.1f us, p99 %.1f us, max "
                "%.1f us; SCHED_FIFO %s, memory %s; stopped: %s",
                static_cast<unsigned long long>(r.cycles), r.duration_s,
                static_cast<unsigned long long>(r.missed_cycles), r.period_mean_ms,
                r.period_jitter_us, r.period_max_ms, r.latency_p50_us, r.latency_p99_us,
                r.latency_max_us, r.realtime_scheduling ? "on" : "off",
                r.memory_locked ? "locked" : "not locked", r.stop_reason.c_str());
  std::string s = b;
  if (!r.realtime_note.empty()) s += "\n  real-time: " + r.realtime_note;
  return s;
}

RtLoopReport RunRtLoop(CanHandDriver* driver, CycleController* controller,
                       const RtLoopConfig& config, const std::atomic<bool>* stop) {
  config.Validate();
  if (driver == nullptr || controller == nullptr) {
    throw std::invalid_argument("RunRtLoop: driver and controller must not be null");
  }
  RtLoopReport report;
  int old_policy = SCHED_OTHER;
  sched_param old_param{};
  bool restore_sched = false;
  if (config.realtime) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
    } else {
      report.realtime_note += std::string("mlockall: ") + std::strerror(errno) + "; ";
    }
    pthread_getschedparam(pthread_self(), &old_policy, &old_param);
    sched_param p{};
    p.sched_priority = config.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (err == 0) {
      report.realtime_scheduling = true;
      restore_sched = true;
    } else {
      report.realtime_note += std::string("SCHED_FIFO: ") + std::strerror(err);
    }
  } else {
    report.realtime_note = "not requested";
  }

  std::vector<double> latency_us;
  std::vector<double> period_s;
  latency_us.reserve(config.max_samples);
  period_s.reserve(config.max_samples);
  const int n = driver->num_coordinates();
  executor::HandState state = executor::MakeHandState(n, driver->torque_kind());
  model::HandVector tau = model::HandVector::Zero(n);
  const Clock& clock = DefaultMonotonicClock();
  const int64_t start = clock.now_ns();
  const auto period_ns =
      static_cast<int64_t>(std::llround(driver->protocol().position_period_s() * 1e9));
  const auto diag_ns = static_cast<int64_t>(config.diagnostics_period_s * 1e9);
  const auto end_ns = config.duration_s > 0.0
                          ? start + static_cast<int64_t>(config.duration_s * 1e9)
                          : INT64_MAX;
  const uint64_t deadline_before = driver->stats().deadline_cycles;
  int64_t next_diag = start + diag_ns;
  double last_t = -1.0;

  for (;;) {
    if (stop != nullptr && stop->load(std::memory_order_acquire)) {
      report.stop_reason = "stop requested (signal)";
      break;
    }
    if (clock.now_ns() >= end_ns) {
      report.stop_reason = "duration reached";
      break;
    }
    const executor::HandIoStatus rs = driver->Read(&state);
    if (rs == executor::HandIoStatus::kNoNewSample) {
      ++report.missed_cycles;
      continue;
    }
    if (rs != executor::HandIoStatus::kOk) {
      report.stop_reason = std::string("driver: ") + std::string(executor::ToString(rs)) +
                           (driver->fault_reason()[0] != '\0'
                                ? std::string(" (") + driver->fault_reason() + ")"
                                : std::string());
      break;
    }
    if (!controller->Update(state, &tau)) {
      tau.setZero();
      (void)driver->Write(tau);
      report.stop_reason = "controller fault";
      break;
    }
    const executor::HandIoStatus ws = driver->Write(tau);
    if (ws == executor::HandIoStatus::kFault) {
      report.stop_reason = std::string("driver fault on write (") + driver->fault_reason() + ")";
      break;
    }
    ++report.cycles;
    if (last_t >= 0.0) {
      const double p = state.t_s - last_t;
      if (p * 1e9 > config.missed_period_factor * static_cast<double>(period_ns)) {
        ++report.missed_cycles;
      }
      if (period_s.size() < period_s.capacity()) period_s.push_back(p);
    }
    last_t = state.t_s;
    const int64_t rx = driver->cycle_rx_wall_ns();
    const int64_t tx = driver->cycle_tx_wall_ns();
    if (rx > 0 && tx >= rx && latency_us.size() < latency_us.capacity()) {
      latency_us.push_back((tx - rx) * 1e-3);
    }
    const int64_t now = clock.now_ns();
    if (now >= next_diag) {
      driver->ReportDiagnostics();  // bounded rate: once per diagnostics period
      next_diag = now + diag_ns;
    }
  }
  report.duration_s = (clock.now_ns() - start) * 1e-9;
  report.fault = driver->fault();
  report.missed_cycles += driver->stats().deadline_cycles - deadline_before;
  if (restore_sched) pthread_setschedparam(pthread_self(), old_policy, &old_param);
  if (report.memory_locked) munlockall();
  if (driver->state() == DriverState::kActive || driver->state() == DriverState::kFault) {
    (void)driver->Deactivate();
  }
  driver->ReportDiagnostics();
  driver->Close();

  if (!period_s.empty()) {
    double sum = 0.0;
    double max = 0.0;
    for (double p : period_s) {
      sum += p;
      max = std::max(max, p);
    }
    const double mean = sum / static_cast<double>(period_s.size());
    double var = 0.0;
    for (double p : period_s) var += (p - mean) * (p - mean);
    report.period_mean_ms = mean * 1e3;
    report.period_jitter_us = std::sqrt(var / static_cast<double>(period_s.size())) * 1e6;
    report.period_max_ms = max * 1e3;
  }
  report.latency_p50_us = internal::Percentile(latency_us, 0.50);
  report.latency_p99_us = internal::Percentile(latency_us, 0.99);
  report.latency_max_us = latency_us.empty() ? 0.0
                                             : *std::max_element(latency_us.begin(),
                                                                 latency_us.end());
  return report;
}

ShutdownSignals::ShutdownSignals() {
  if (internal::g_shutdown_installed.exchange(true)) {
    throw std::logic_error("ShutdownSignals: only one instance may exist at a time");
  }
  internal::g_shutdown_requested.store(false);
  internal::g_shutdown_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = internal::OnShutdownSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking poll returns so the loop sees the flag
  sigaction(SIGINT, &sa, &internal::g_old_int);
  sigaction(SIGTERM, &sa, &internal::g_old_term);
}

ShutdownSignals::~ShutdownSignals() {
  sigaction(SIGINT, &internal::g_old_int, nullptr);
  sigaction(SIGTERM, &internal::g_old_term, nullptr);
  internal::g_shutdown_installed.store(false);
}

const std::atomic<bool>& ShutdownSignals::requested() const noexcept {
  return internal::g_shutdown_requested;
}

int ShutdownSignals::signal_number() const noexcept {
  return internal::g_shutdown_signal.load(std::memory_order_relaxed);
}

BusStatus RecordingBus::Send(const CanFrame& frame) noexcept {
  const BusStatus s = inner_->Send(frame);
  if (s == BusStatus::kOk) {
    CanFrame copy = frame;
    copy.timestamp_ns = DefaultWallClock().now_ns();
    (void)recorder_->Record(copy);
  }
  return s;
}

BusStatus RecordingBus::Receive(CanFrame* frame, int64_t timeout_ns) noexcept {
  const BusStatus s = inner_->Receive(frame, timeout_ns);
  if (s == BusStatus::kOk) (void)recorder_->Record(*frame);
  return s;
}

}  // namespace vsg::hardware
