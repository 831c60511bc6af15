#pragma once
/// @file
/// An in-process CAN bus for tests and benchmarks: any number of nodes, kernel-like filters,
/// and fault injection (drop, delay, duplicate, corrupt, reorder, unknown identifiers, error
/// frames, bus-off). Deterministic for a seed.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "hardware/can_bus.h"
#include "hardware/clock.h"

namespace vsg::hardware {

/// What a fault rule does to a frame that matches it.
enum class FaultKind : uint8_t {
  kDrop,          ///< The frame is lost.
  kDelay,         ///< The frame is delivered delay_ns later (later frames may overtake it).
  kDuplicate,     ///< The frame is delivered twice.
  kCorrupt,       ///< One random payload bit flips (a frame the CRC did not catch); a frame
                  ///< without payload gets a wrong DLC instead.
  kWrongDlc,      ///< The DLC becomes `dlc` (payload bytes past it are cleared).
  kReorder,       ///< The frame is held back and delivered right after the next frame.
  kUnknownFrame,  ///< After the frame, a frame with identifier `inject_id` and a random
                  ///< payload appears (another node the host does not know).
  kErrorFrame,    ///< After the frame, every node receives the error frame for `state`
                  ///< (and the bus state becomes `state`).
  kBusOff,        ///< After the frame, the bus goes bus-off: every Send fails until Restart.
};
/// The names of FaultKind in logs and messages (model/enum_names.h).
inline constexpr auto kFaultKindNames = model::MakeEnumTable<FaultKind>({
    {FaultKind::kDrop, "drop"},
    {FaultKind::kDelay, "delay"},
    {FaultKind::kDuplicate, "duplicate"},
    {FaultKind::kCorrupt, "corrupt"},
    {FaultKind::kWrongDlc, "wrong-dlc"},
    {FaultKind::kReorder, "reorder"},
    {FaultKind::kUnknownFrame, "unknown-frame"},
    {FaultKind::kErrorFrame, "error-frame"},
    {FaultKind::kBusOff, "bus-off"},
});

/// Name of a fault kind ("drop", "delay", …) (a name of the table: a literal, so null-terminated;
/// "unknown" outside the enumeration).
/// @note real-time safe
[[nodiscard]] const char* ToString(FaultKind kind) noexcept;

/// One fault-injection rule. Rules are applied in the order they were added.
struct FaultRule {
  FaultKind kind = FaultKind::kDrop;
  /// Frames the rule applies to (kernel filter semantics). mask 0: every standard frame.
  CanFilter match{0, 0, false};
  double probability = 1.0;  ///< Chance that a matching frame is affected, in [0, 1].
  int64_t skip = 0;          ///< Let this many matching frames pass unaffected first.
  int64_t count = -1;        ///< Affect at most this many frames; -1: no limit.
  int64_t delay_ns = 0;      ///< kDelay: added latency [ns], > 0.
  uint8_t dlc = 0;           ///< kWrongDlc: the DLC to put on the frame, 0..8.
  uint32_t inject_id = 0x7F0;  ///< kUnknownFrame: identifier of the injected frame.
  CanErrorState state = CanErrorState::kPassive;  ///< kErrorFrame: announced state.
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void Validate() const;
};

/// State of the link behind every node of an in-process bus (what `ip link set … down` and
/// removing a USB adapter do to a SocketCAN interface).
enum class LinkState : uint8_t {
  kUp,    ///< Normal operation.
  kDown,  ///< Send and Receive return kNetworkDown; frames on the way are lost.
  kGone,  ///< The interface vanished: every node opened so far returns kNoDevice for good
          ///< (its socket must be reopened); Open throws until the link is up again.
};

/// Counts of what the bus did.
struct InProcessBusStats {
  uint64_t sent = 0;          ///< Frames nodes handed to Send successfully.
  uint64_t delivered = 0;     ///< Frames placed into receive queues.
  uint64_t dropped = 0;
  uint64_t delayed = 0;
  uint64_t duplicated = 0;
  uint64_t corrupted = 0;
  uint64_t reordered = 0;
  uint64_t injected = 0;      ///< Unknown and error frames injected.
  uint64_t queue_overflows = 0;  ///< Deliveries lost because a receive queue was full.
};

/// Options of an in-process bus.
struct InProcessBusOptions {
  int queue_capacity = 4096;     ///< Receive queue length of each node (frames), ≥ 1.
  uint64_t seed = 1;             ///< Seed of the fault-injection random engine.
  const Clock* clock = nullptr;  ///< Time for timestamps and delays; null: the wall clock.
  /// Throws std::invalid_argument when queue_capacity < 1.
  void Validate() const;
};

namespace internal {
class BusCore;
}

/// The bus itself. Nodes keep it alive; it may be destroyed before them.
class InProcessBus {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit InProcessBus(InProcessBusOptions options = {});
  ~InProcessBus();
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;

  /// Opens a node named `interface_name` (the name it reports for logs). Throws
  /// std::invalid_argument for an empty name and std::system_error (ENODEV) while the link is
  /// kGone. @note not real-time safe
  [[nodiscard]] std::unique_ptr<CanBus> Open(const std::string& interface_name,
                                             CanNodeOptions options = {});

  /// Adds a fault rule (validated, throws std::invalid_argument). @note not real-time safe
  void AddFault(const FaultRule& rule);
  /// Removes every fault rule and delivers any held-back (reordered) frame.
  void ClearFaults();
  /// Puts `frame` on the bus as if a node outside the test had sent it (no faults applied);
  /// an error frame also sets the bus state it announces. Throws std::invalid_argument for a
  /// frame that is not well formed.
  void Inject(const CanFrame& frame);
  /// Sets the fault-confinement state of the bus and tells every node with an error frame;
  /// kBusOff makes every Send fail until a node calls Restart().
  void SetState(CanErrorState state);
  /// Takes the link of the nodes named `interface_name` down, removes it or brings it back
  /// (LinkState); nodes of other names (e.g. the hand's side) are not affected. Going down or
  /// away drops their queued frames; nodes opened after kGone work again once it is kUp.
  void SetLink(const std::string& interface_name, LinkState state);
  [[nodiscard]] LinkState link(const std::string& interface_name) const;
  /// Calls `tap` (under the bus lock, from the sending thread) with every frame put on the
  /// bus, after faults; null removes it. For tests that check everything on the wire.
  void SetTap(std::function<void(const CanFrame&)> tap);

  [[nodiscard]] InProcessBusStats stats() const;
  [[nodiscard]] CanErrorState state() const;

 private:
  std::shared_ptr<internal::BusCore> core_;
};

}  // namespace vsg::hardware
