#include "hardware/in_process_bus.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <system_error>
#include <cerrno>
#include <utility>
#include <vector>

namespace vsg::hardware {

const char* ToString(FaultKind kind) noexcept { return kFaultKindNames.Name(kind).data(); }

void FaultRule::Validate() const {
  const std::string what = std::string("FaultRule (") + ToString(kind) + ")";
  if (!(probability >= 0.0 && probability <= 1.0)) {
    throw std::invalid_argument(what + ": probability " + std::to_string(probability) +
                                " outside [0, 1]");
  }
  if (skip < 0) throw std::invalid_argument(what + ": skip must be ≥ 0");
  if (count < -1) throw std::invalid_argument(what + ": count must be ≥ 0 or -1 (no limit)");
  if (kind == FaultKind::kDelay && delay_ns <= 0) {
    throw std::invalid_argument(what + ": delay_ns must be > 0");
  }
  if (dlc > kCanMaxDlc) throw std::invalid_argument(what + ": dlc must be ≤ 8");
  if ((inject_id & ~kCanStandardIdMask) != 0) {
    throw std::invalid_argument(what + ": inject_id must be an 11-bit identifier");
  }
}

void InProcessBusOptions::Validate() const {
  if (queue_capacity < 1) {
    throw std::invalid_argument("InProcessBusOptions.queue_capacity = " +
                                std::to_string(queue_capacity) + ": must be ≥ 1");
  }
}

namespace internal {

struct QueuedFrame {
  int64_t deliver_at_ns = 0;
  CanFrame frame;
};

struct NodeState {
  std::string name;
  CanNodeOptions options;
  std::vector<QueuedFrame> queue;  // reserved to the capacity: never reallocates
  std::condition_variable cv;
  BusHealth health;
  uint64_t epoch = 0;  // the link epoch it was opened in (kGone starts a new one)
  struct LinkEntry* link = nullptr;
};

// The link of one interface name.
struct LinkEntry {
  LinkState state = LinkState::kUp;
  uint64_t epoch = 0;
};

struct RuleState {
  FaultRule rule;
  int64_t seen = 0;
  int64_t affected = 0;
};

class BusCore {
 public:
  explicit BusCore(const InProcessBusOptions& o)
      : capacity_(o.queue_capacity),
        clock_(o.clock != nullptr ? o.clock : &DefaultWallClock()),
        rng_(o.seed) {
    held_.reserve(64);
  }

  void Attach(NodeState* node) {
    std::lock_guard lock(mu_);
    LinkEntry& link = links_[node->name];
    if (link.state == LinkState::kGone) {
      throw std::system_error(ENODEV, std::generic_category(),
                              "InProcessBus::Open '" + node->name + "'");
    }
    node->link = &link;
    node->epoch = link.epoch;
    node->queue.reserve(static_cast<size_t>(capacity_));
    nodes_.push_back(node);
  }
  void Detach(NodeState* node) {
    std::lock_guard lock(mu_);
    nodes_.erase(std::remove(nodes_.begin(), nodes_.end(), node), nodes_.end());
  }

  static BusStatus LinkStatus(const NodeState* node) noexcept {
    if (node->epoch != node->link->epoch) return BusStatus::kNoDevice;
    if (node->link->state == LinkState::kDown) return BusStatus::kNetworkDown;
    return BusStatus::kOk;
  }

  void SetLink(const std::string& name, LinkState s) {
    std::lock_guard lock(mu_);
    LinkEntry& link = links_[name];
    if (s == LinkState::kGone && link.state != LinkState::kGone) ++link.epoch;
    link.state = s;
    if (s != LinkState::kUp) {
      for (NodeState* n : nodes_) {
        if (n->link != &link) continue;
        n->queue.clear();
        n->cv.notify_all();
      }
    }
  }
  LinkState link(const std::string& name) const {
    std::lock_guard lock(mu_);
    const auto it = links_.find(name);
    return it == links_.end() ? LinkState::kUp : it->second.state;
  }

  BusStatus Send(NodeState* from, const CanFrame& in) noexcept {
    std::lock_guard lock(mu_);
    if (const BusStatus l = LinkStatus(from); l != BusStatus::kOk) {
      ++from->health.tx_failed;
      return l;
    }
    if (!IsWellFormed(in)) {
      ++from->health.tx_failed;
      return BusStatus::kInvalidFrame;
    }
    if (state_ == CanErrorState::kBusOff) {
      ++from->health.tx_failed;
      return BusStatus::kBusOff;
    }
    ++stats_.sent;
    const int64_t now = clock_->now_ns();
    CanFrame f = in;
    f.timestamp_ns = 0;
    int64_t delay = 0;
    int copies = 1;
    bool drop = false;
    bool hold = false;
    // Post-frame actions, at most one of each per frame.
    const FaultRule* unknown = nullptr;
    const FaultRule* error = nullptr;
    bool bus_off = false;
    for (RuleState& rs : rules_) {
      const FaultRule& r = rs.rule;
      if (!Matches(r.match, f)) continue;
      ++rs.seen;
      if (rs.seen <= r.skip) continue;
      if (r.count >= 0 && rs.affected >= r.count) continue;
      if (r.probability < 1.0 && Uniform() >= r.probability) continue;
      ++rs.affected;
      switch (r.kind) {
        case FaultKind::kDrop: drop = true; break;
        case FaultKind::kDelay:
          delay += r.delay_ns;
          ++stats_.delayed;
          break;
        case FaultKind::kDuplicate:
          copies = 2;
          ++stats_.duplicated;
          break;
        case FaultKind::kCorrupt:
          Corrupt(&f);
          ++stats_.corrupted;
          break;
        case FaultKind::kWrongDlc:
          f.dlc = r.dlc;
          std::fill(f.data.begin() + r.dlc, f.data.end(), uint8_t{0});
          ++stats_.corrupted;
          break;
        case FaultKind::kReorder: hold = true; break;
        case FaultKind::kUnknownFrame: unknown = &r; break;
        case FaultKind::kErrorFrame: error = &r; break;
        case FaultKind::kBusOff: bus_off = true; break;
      }
      if (drop) break;
    }
    if (drop) {
      ++stats_.dropped;
    } else if (hold && held_.size() < held_.capacity()) {
      ++stats_.reordered;
      held_.push_back(f);
    } else {
      for (int c = 0; c < copies; ++c) Deliver(from, f, now + delay);
      ReleaseHeld(from, now);
    }
    if (unknown != nullptr) {
      CanFrame u;
      u.id = unknown->inject_id;
      u.dlc = static_cast<uint8_t>(rng_() % (kCanMaxDlc + 1));
      for (int i = 0; i < u.dlc; ++i) u.data[i] = static_cast<uint8_t>(rng_());
      ++stats_.injected;
      Deliver(nullptr, u, now);
    }
    if (error != nullptr) SetStateLocked(error->state, now);
    if (bus_off) SetStateLocked(CanErrorState::kBusOff, now);
    return BusStatus::kOk;
  }

  BusStatus Receive(NodeState* node, CanFrame* out, int64_t timeout_ns) noexcept {
    std::unique_lock lock(mu_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::nanoseconds(
                                                                 std::max<int64_t>(timeout_ns, 0));
    for (;;) {
      if (const BusStatus l = LinkStatus(node); l != BusStatus::kOk) return l;
      const int64_t now = clock_->now_ns();
      int64_t earliest = INT64_MAX;
      for (auto it = node->queue.begin(); it != node->queue.end(); ++it) {
        if (it->deliver_at_ns <= now) {
          *out = it->frame;
          out->timestamp_ns = it->deliver_at_ns;
          node->queue.erase(it);
          if (out->error) {
            ++node->health.error_frames;
            const CanErrorInfo info = DecodeErrorFrame(*out);
            if (info.has_counters) {
              node->health.tx_error_count = info.tx_error_count;
              node->health.rx_error_count = info.rx_error_count;
            }
          }
          return BusStatus::kOk;
        }
        earliest = std::min(earliest, it->deliver_at_ns);
      }
      const auto real_now = std::chrono::steady_clock::now();
      if (timeout_ns <= 0 || real_now >= deadline) return BusStatus::kTimeout;
      auto wake = deadline;
      if (earliest != INT64_MAX) {
        wake = std::min(wake, real_now + std::chrono::nanoseconds(earliest - now));
      }
      node->cv.wait_until(lock, wake);
    }
  }

  BusHealth Health(const NodeState* node) const noexcept {
    std::lock_guard lock(mu_);
    BusHealth h = node->health;
    h.state = state_;
    return h;
  }

  BusStatus Restart() noexcept {
    std::lock_guard lock(mu_);
    CanFrame f;
    f.error = true;
    f.dlc = kCanMaxDlc;
    f.id = kCanErrRestarted | kCanErrController;
    f.data[1] = kCanCtrlActive;
    state_ = CanErrorState::kActive;
    Deliver(nullptr, f, clock_->now_ns());
    return BusStatus::kOk;
  }

  void AddFault(const FaultRule& rule) {
    std::lock_guard lock(mu_);
    rules_.push_back(RuleState{rule});
  }
  void ClearFaults() {
    std::lock_guard lock(mu_);
    rules_.clear();
    ReleaseHeld(nullptr, clock_->now_ns());
  }
  void Inject(const CanFrame& frame) {
    std::lock_guard lock(mu_);
    ++stats_.injected;
    if (frame.error) {
      const CanErrorInfo info = DecodeErrorFrame(frame);
      if (info.has_state) state_ = info.state;
    }
    Deliver(nullptr, frame, clock_->now_ns());
  }
  void SetState(CanErrorState s) {
    std::lock_guard lock(mu_);
    SetStateLocked(s, clock_->now_ns());
  }
  void SetTap(std::function<void(const CanFrame&)> tap) {
    std::lock_guard lock(mu_);
    tap_ = std::move(tap);
  }
  InProcessBusStats stats() const {
    std::lock_guard lock(mu_);
    return stats_;
  }
  CanErrorState state() const {
    std::lock_guard lock(mu_);
    return state_;
  }

 private:
  double Uniform() noexcept { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }

  void Corrupt(CanFrame* f) noexcept {
    if (f->rtr || f->dlc == 0) {
      f->rtr = false;
      f->dlc = static_cast<uint8_t>(1 + rng_() % kCanMaxDlc);
      return;
    }
    const auto bit = static_cast<int>(rng_() % (8u * f->dlc));
    f->data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }

  void SetStateLocked(CanErrorState s, int64_t now) noexcept {
    state_ = s;
    ++stats_.injected;
    Deliver(nullptr, MakeErrorFrame(s, s >= CanErrorState::kPassive ? 128 : 0, 0), now);
  }

  void ReleaseHeld(NodeState* from, int64_t now) noexcept {
    for (const CanFrame& h : held_) Deliver(from, h, now);
    held_.clear();
  }

  // Puts one frame on the wire: the tap sees it, every other node (and the sender when it
  // asked for its own frames) receives it if its filters pass it.
  void Deliver(NodeState* from, const CanFrame& f, int64_t at) noexcept {
    if (tap_) tap_(f);
    for (NodeState* n : nodes_) {
      if (n == from && !n->options.receive_own) continue;
      if (LinkStatus(n) != BusStatus::kOk) continue;  // a down or vanished link receives nothing
      if (f.error) {
        if (!n->options.error_frames) continue;
      } else if (!n->options.filters.empty() &&
                 std::none_of(n->options.filters.begin(), n->options.filters.end(),
                              [&f](const CanFilter& flt) { return Matches(flt, f); })) {
        continue;
      }
      if (n->queue.size() >= static_cast<size_t>(capacity_)) {
        ++n->health.rx_dropped;
        ++stats_.queue_overflows;
        continue;
      }
      n->queue.push_back(QueuedFrame{at, f});
      ++stats_.delivered;
      n->cv.notify_one();
    }
  }

  mutable std::mutex mu_;
  const int capacity_;
  const Clock* clock_;
  std::mt19937_64 rng_;
  std::vector<NodeState*> nodes_;
  std::vector<RuleState> rules_;
  std::vector<CanFrame> held_;
  CanErrorState state_ = CanErrorState::kActive;
  std::map<std::string, LinkEntry> links_;  // map nodes: stable addresses for NodeState::link
  InProcessBusStats stats_;
  std::function<void(const CanFrame&)> tap_;
};

namespace {

class InProcessNode final : public CanBus {
 public:
  InProcessNode(std::shared_ptr<BusCore> core, const std::string& name, CanNodeOptions options)
      : core_(std::move(core)) {
    state_.name = name;
    state_.options = std::move(options);
    core_->Attach(&state_);
  }
  ~InProcessNode() override { core_->Detach(&state_); }

  BusStatus Send(const CanFrame& frame) noexcept override { return core_->Send(&state_, frame); }
  BusStatus Receive(CanFrame* frame, int64_t timeout_ns) noexcept override {
    return core_->Receive(&state_, frame, timeout_ns);
  }
  BusHealth health() const noexcept override { return core_->Health(&state_); }
  const char* interface_name() const noexcept override { return state_.name.c_str(); }
  BusStatus Restart() noexcept override { return core_->Restart(); }

 private:
  std::shared_ptr<BusCore> core_;
  NodeState state_;
};

}  // namespace
}  // namespace internal

InProcessBus::InProcessBus(InProcessBusOptions options) {
  options.Validate();
  core_ = std::make_shared<internal::BusCore>(options);
}

InProcessBus::~InProcessBus() = default;

std::unique_ptr<CanBus> InProcessBus::Open(const std::string& interface_name,
                                           CanNodeOptions options) {
  if (interface_name.empty()) {
    throw std::invalid_argument("InProcessBus::Open: the interface name must not be empty");
  }
  return std::make_unique<internal::InProcessNode>(core_, interface_name, std::move(options));
}

void InProcessBus::AddFault(const FaultRule& rule) {
  rule.Validate();
  core_->AddFault(rule);
}

void InProcessBus::ClearFaults() { core_->ClearFaults(); }

void InProcessBus::Inject(const CanFrame& frame) {
  if (!IsWellFormed(frame)) {
    throw std::invalid_argument("InProcessBus::Inject: frame with id 0x" +
                                [](uint32_t id) {
                                  char b[16];
                                  std::snprintf(b, sizeof b, "%X", id);
                                  return std::string(b);
                                }(frame.id) +
                                " is not well formed (DLC > 8 or identifier out of range)");
  }
  core_->Inject(frame);
}

void InProcessBus::SetState(CanErrorState state) { core_->SetState(state); }

void InProcessBus::SetLink(const std::string& interface_name, LinkState state) {
  core_->SetLink(interface_name, state);
}
LinkState InProcessBus::link(const std::string& interface_name) const {
  return core_->link(interface_name);
}

void InProcessBus::SetTap(std::function<void(const CanFrame&)> tap) {
  core_->SetTap(std::move(tap));
}

InProcessBusStats InProcessBus::stats() const { return core_->stats(); }
CanErrorState InProcessBus::state() const { return core_->state(); }

}  // namespace vsg::hardware
