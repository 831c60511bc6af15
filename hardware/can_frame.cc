#include "hardware/can_frame.h"

#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>

namespace vsg::hardware {

static_assert(kCanErrTxTimeout == CAN_ERR_TX_TIMEOUT);
static_assert(kCanErrLostArbitration == CAN_ERR_LOSTARB);
static_assert(kCanErrController == CAN_ERR_CRTL);
static_assert(kCanErrProtocol == CAN_ERR_PROT);
static_assert(kCanErrTransceiver == CAN_ERR_TRX);
static_assert(kCanErrNoAck == CAN_ERR_ACK);
static_assert(kCanErrBusOff == CAN_ERR_BUSOFF);
static_assert(kCanErrBusError == CAN_ERR_BUSERROR);
static_assert(kCanErrRestarted == CAN_ERR_RESTARTED);
static_assert(kCanErrCounters == CAN_ERR_CNT);
static_assert(kCanErrClassMask == CAN_ERR_MASK);
static_assert(kCanCtrlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW);
static_assert(kCanCtrlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW);
static_assert(kCanCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING);
static_assert(kCanCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING);
static_assert(kCanCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE);
static_assert(kCanCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE);
static_assert(kCanCtrlActive == CAN_ERR_CRTL_ACTIVE);
static_assert(kCanStandardIdMask == CAN_SFF_MASK && kCanExtendedIdMask == CAN_EFF_MASK);
static_assert(kCanMaxDlc == CAN_MAX_DLEN);

bool SameContent(const CanFrame& a, const CanFrame& b) noexcept {
  if (a.id != b.id || a.extended != b.extended || a.rtr != b.rtr || a.error != b.error ||
      a.dlc != b.dlc || a.dlc > kCanMaxDlc) {
    return false;
  }
  if (a.rtr) return true;
  return std::equal(a.data.begin(), a.data.begin() + a.dlc, b.data.begin());
}

bool IsWellFormed(const CanFrame& frame) noexcept {
  if (frame.dlc > kCanMaxDlc) return false;
  if (frame.error) return (frame.id & ~kCanErrClassMask) == 0;
  return (frame.id & ~(frame.extended ? kCanExtendedIdMask : kCanStandardIdMask)) == 0;
}

bool Matches(const CanFilter& filter, const CanFrame& frame) noexcept {
  if (frame.error || frame.extended != filter.extended) return false;
  return (frame.id & filter.mask) == (filter.id & filter.mask);
}

const char* ToString(CanErrorState state) noexcept {
  return kCanErrorStateNames.Name(state).data();
}

CanErrorInfo DecodeErrorFrame(const CanFrame& frame) noexcept {
  CanErrorInfo info;
  if (!frame.error) return info;
  info.valid = true;
  const uint32_t cls = frame.id & kCanErrClassMask;
  auto raise = [&info](CanErrorState s) {
    if (!info.has_state || s > info.state) info.state = s;
    info.has_state = true;
  };
  if ((cls & kCanErrController) != 0) {
    const uint8_t ctrl = frame.data[1];
    info.rx_overflow = (ctrl & kCanCtrlRxOverflow) != 0;
    info.tx_overflow = (ctrl & kCanCtrlTxOverflow) != 0;
    if ((ctrl & kCanCtrlActive) != 0) raise(CanErrorState::kActive);
    if ((ctrl & (kCanCtrlRxWarning | kCanCtrlTxWarning)) != 0) raise(CanErrorState::kWarning);
    if ((ctrl & (kCanCtrlRxPassive | kCanCtrlTxPassive)) != 0) raise(CanErrorState::kPassive);
  }
  if ((cls & kCanErrRestarted) != 0) {
    info.restarted = true;
    raise(CanErrorState::kActive);
  }
  if ((cls & kCanErrBusOff) != 0) raise(CanErrorState::kBusOff);
  info.tx_timeout = (cls & kCanErrTxTimeout) != 0;
  info.no_ack = (cls & kCanErrNoAck) != 0;
  info.protocol = (cls & kCanErrProtocol) != 0;
  info.bus_error = (cls & kCanErrBusError) != 0;
  info.transceiver = (cls & kCanErrTransceiver) != 0;
  // Drivers fill data[6..7] with the counters either with the explicit flag (kernel ≥ 5.16)
  // or together with a controller-state report.
  if ((cls & (kCanErrCounters | kCanErrController)) != 0 && frame.dlc >= 8) {
    info.has_counters = true;
    info.tx_error_count = frame.data[6];
    info.rx_error_count = frame.data[7];
  }
  return info;
}

CanFrame MakeErrorFrame(CanErrorState state, uint8_t tx_error_count,
                        uint8_t rx_error_count) noexcept {
  CanFrame f;
  f.error = true;
  f.dlc = CAN_ERR_DLC;
  f.id = kCanErrCounters;
  switch (state) {
    case CanErrorState::kActive:
      f.id |= kCanErrController;
      f.data[1] = kCanCtrlActive;
      break;
    case CanErrorState::kWarning:
      f.id |= kCanErrController;
      f.data[1] = kCanCtrlRxWarning | kCanCtrlTxWarning;
      break;
    case CanErrorState::kPassive:
      f.id |= kCanErrController;
      f.data[1] = kCanCtrlRxPassive | kCanCtrlTxPassive;
      break;
    case CanErrorState::kBusOff:
      f.id |= kCanErrBusOff;
      break;
  }
  f.data[6] = tx_error_count;
  f.data[7] = rx_error_count;
  return f;
}

}  // namespace vsg::hardware
