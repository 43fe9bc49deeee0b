#include "hndp/bridge/socketcan.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hndp::bridge {

namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

void ToKernel(const CanFrame& f, canfd_frame* k) {
  std::memset(k, 0, sizeof *k);
  k->can_id = f.id & (f.extended() ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (f.extended()) k->can_id |= CAN_EFF_FLAG;
  if (f.remote()) k->can_id |= CAN_RTR_FLAG;
  k->len = f.len;
  if (f.fd()) {
    if (f.flags & CanFrame::kFdBrs) k->flags |= CANFD_BRS;
    if (f.flags & CanFrame::kFdEsi) k->flags |= CANFD_ESI;
  }
  std::memcpy(k->data, f.data, f.len);
}

void FromKernel(const canfd_frame& k, bool fd, CanFrame* f) {
  *f = CanFrame{};
  if (k.can_id & CAN_ERR_FLAG) {
    f->flags |= CanFrame::kError;
    f->id = k.can_id & CAN_ERR_MASK;
  } else if (k.can_id & CAN_EFF_FLAG) {
    f->flags |= CanFrame::kExtended;
    f->id = k.can_id & CAN_EFF_MASK;
  } else {
    f->id = k.can_id & CAN_SFF_MASK;
  }
  if (k.can_id & CAN_RTR_FLAG) f->flags |= CanFrame::kRemote;
  f->len = k.len;
  if (fd) {
    f->flags |= CanFrame::kFd;
    if (k.flags & CANFD_BRS) f->flags |= CanFrame::kFdBrs;
    if (k.flags & CANFD_ESI) f->flags |= CanFrame::kFdEsi;
  }
  std::memcpy(f->data, k.data, k.len > kCanFdMaxData ? kCanFdMaxData : k.len);
}

}  // namespace

bool SocketCanEndpoint::KernelHasCan(std::string* why) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    *why = Errno("socket(PF_CAN, SOCK_RAW, CAN_RAW)") +
           " — this kernel has no SocketCAN (modprobe can can_raw; vcan for a virtual bus)";
    return false;
  }
  close(s);
  return true;
}

SocketCanEndpoint::~SocketCanEndpoint() { Close(); }

void SocketCanEndpoint::Close() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

bool SocketCanEndpoint::Open(const std::string& iface, const SocketCanOptions& o,
                             std::string* error) {
  Close();
  iface_ = iface;
  const std::string p = iface + ": ";
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    *error = p + "interface name must be 1.." + std::to_string(IFNAMSIZ - 1) + " characters";
    return false;
  }
  fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    *error = p + Errno("socket(PF_CAN, SOCK_RAW, CAN_RAW)") +
             " (kernel without CAN support? modprobe can_raw)";
    return false;
  }
  auto fail = [&](const std::string& what) {
    *error = p + Errno(what);
    Close();
    return false;
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) return fail("no such CAN interface (SIOCGIFINDEX)");
  if (o.fd) {
    const int on = 1;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0)
      return fail("CAN_RAW_FD_FRAMES (interface or kernel without CAN FD)");
    fd_frames_ = true;
  }
  if (o.filter_count > 0) {
    can_filter filters[16];
    for (int i = 0; i < o.filter_count && i < 16; ++i) {
      filters[i].can_id = o.filter_id[static_cast<size_t>(i)];
      filters[i].can_mask = o.filter_mask[static_cast<size_t>(i)];
    }
    if (setsockopt(
            fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
            static_cast<socklen_t>(sizeof(can_filter) * static_cast<size_t>(o.filter_count))) < 0)
      return fail("CAN_RAW_FILTER");
  }
  if (o.error_frames) {
    const can_err_mask_t mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT |
                                CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                CAN_ERR_RESTARTED | CAN_ERR_CNT;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) < 0)
      return fail("CAN_RAW_ERR_FILTER");
  }
  if (o.receive_own) {
    const int on = 1;
    if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) < 0)
      return fail("CAN_RAW_RECV_OWN_MSGS");
  }
  if (o.timestamps) {
    const int flags = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE |
                      SOF_TIMESTAMPING_RX_HARDWARE | SOF_TIMESTAMPING_RAW_HARDWARE;
    if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPING, &flags, sizeof flags) < 0) {
      const int on = 1;
      setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);  // best effort
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("bind");
  state_ = CanBusState::kErrorActive;
  return true;
}

int SocketCanEndpoint::Write(const CanFrame& f) {
  canfd_frame k;
  ToKernel(f, &k);
  const size_t size = f.fd() ? CANFD_MTU : CAN_MTU;
  if (f.fd() && !fd_frames_) return EINVAL;
  const ssize_t n = write(fd_, &k, size);
  if (n == static_cast<ssize_t>(size)) return 0;
  return n < 0 ? errno : EIO;
}

TxStatus SocketCanEndpoint::Enqueue(const CanFrame& f) {
  switch (queue_.Push(f)) {
    case TxRetryQueue::Result::kQueued:
      ++counters_.tx_queued;
      return TxStatus::kQueued;
    case TxRetryQueue::Result::kReplaced:
      ++counters_.tx_replaced;
      return TxStatus::kQueued;
    case TxRetryQueue::Result::kDroppedOldest:
      ++counters_.tx_queued;
      ++counters_.tx_dropped;
      return TxStatus::kDropped;
  }
  return TxStatus::kError;
}

void SocketCanEndpoint::Flush() {
  while (!queue_.empty()) {
    const int err = Write(queue_.front());
    if (err == ENOBUFS || err == EAGAIN) return;
    queue_.Pop();
    if (err == 0) ++counters_.tx_frames;
  }
}

TxStatus SocketCanEndpoint::Send(const CanFrame& f) {
  if (fd_ < 0) return TxStatus::kError;
  if (state_ == CanBusState::kBusOff) return TxStatus::kBusOff;
  Flush();
  if (!queue_.empty()) return Enqueue(f);  // keep order behind frames still waiting
  const int err = Write(f);
  if (err == 0) {
    ++counters_.tx_frames;
    return TxStatus::kSent;
  }
  if (err == ENOBUFS || err == EAGAIN) return Enqueue(f);
  if (err == ENETDOWN)
    return TxStatus::kBusOff;  // interface down (e.g. bus-off without restart-ms)
  return TxStatus::kError;
}

bool SocketCanEndpoint::Receive(CanFrame* out, int64_t deadline_ns, Clock& clock) {
  if (fd_ < 0) return false;
  for (;;) {
    Flush();
    canfd_frame k{};
    iovec iov{&k, sizeof k};
    alignas(cmsghdr) char control[256];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n == CAN_MTU || n == CANFD_MTU) {
      FromKernel(k, n == CANFD_MTU, out);
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SO_TIMESTAMPING) {
          timespec ts[3];
          std::memcpy(ts, CMSG_DATA(c), sizeof ts);
          const timespec& t = (ts[2].tv_sec || ts[2].tv_nsec) ? ts[2] : ts[0];  // hardware if given
          out->timestamp_ns = static_cast<int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
        } else if (c->cmsg_type == SO_TIMESTAMP) {
          timeval tv;
          std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
          out->timestamp_ns = static_cast<int64_t>(tv.tv_sec) * kNsPerS + tv.tv_usec * 1000;
        }
      }
      ++counters_.rx_frames;
      if (out->error()) {
        ++counters_.error_frames;
        const CanErrorInfo e = DecodeErrorFrame(*out);
        if (e.restarted)
          state_ = CanBusState::kErrorActive;
        else if (e.state > state_ || e.bus_off)
          state_ = e.state;
      }
      return true;
    }
    if (n >= 0) continue;  // short read: not a CAN frame, ignore
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    const int64_t now = clock.Now();
    if (now >= deadline_ns) return false;
    pollfd p{fd_, POLLIN, 0};
    if (!queue_.empty()) p.events |= POLLOUT;
    const int64_t wait_us = (deadline_ns - now + 999) / 1000;
    timespec ts{static_cast<time_t>(wait_us / 1000000),
                static_cast<long>((wait_us % 1000000) * 1000)};
    ppoll(&p, 1, &ts, nullptr);
  }
}

}  // namespace hndp::bridge
