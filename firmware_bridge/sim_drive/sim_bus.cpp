#include "hndp/bridge/sim_bus.h"

#include <cmath>

namespace hndp::bridge {

struct SimDriveBank::Node final : BusNode, FrameSink {
  Node(const SimDriveParams& p) : drive(p, this) {}
  void OnFrame(const CanFrame& f, int64_t now) override { drive.OnFrame(f, now); }
  void OnTime(int64_t now) override { drive.OnTime(now); }
  void Emit(const CanFrame& f) override { port->Send(f); }
  SimDrive drive;
  InProcPort* port = nullptr;
};

SimDriveBank::SimDriveBank(InProcBus& bus, const BusConfig& c, const JointLimits* limits,
                           const double* q0, bool start_in_fault) {
  count_ = c.joints;
  for (int j = 0; j < c.joints; ++j) {
    const JointMapping& m = c.joint[j];
    SimDriveParams p;
    p.node_id = m.node_id;
    p.initial_position = RadToCounts(m, q0 ? q0[j] : 0.0);
    p.max_velocity = 1.5 * limits[j].v_max * m.counts_per_rad;
    p.max_acceleration = 3.0 * limits[j].a_max * m.counts_per_rad;
    p.quick_stop_deceleration =
        static_cast<uint32_t>(std::fmin(4e9, 2.0 * limits[j].a_max * m.counts_per_rad));
    p.start_in_fault = start_in_fault;
    nodes_[j] = std::make_unique<Node>(p);
    nodes_[j]->port = bus.Attach(nodes_[j].get());
  }
}

SimDriveBank::~SimDriveBank() = default;

SimDrive& SimDriveBank::drive(int j) { return nodes_[j]->drive; }
InProcPort* SimDriveBank::port(int j) { return nodes_[j]->port; }

void SimDriveBank::PowerOn(int64_t now) {
  for (int j = 0; j < count_; ++j) nodes_[j]->drive.PowerOn(now);
}

}  // namespace hndp::bridge
