#include "bench/episode/telemetry_recorder.h"

#include <cmath>

namespace deltabench::bench {

std::vector<std::string> TelemetryRecorder::Columns() {
  std::vector<std::string> c = {"t[s]"};
  auto add3 = [&c](const std::string& name, const std::string& unit) {
    for (const char* axis : {"x", "y", "z"}) c.push_back(name + "." + axis + "[" + unit + "]");
  };
  add3("p_WB", "m");
  for (const char* q : {"w", "x", "y", "z"}) c.push_back(std::string("q_WB.") + q + "[-]");
  add3("v_WB", "m/s");
  add3("omega_B", "rad/s");
  add3("p_ref", "m");
  add3("v_ref", "m/s");
  add3("p_WB_est", "m");
  add3("v_WB_est", "m/s");
  add3("attitude_error_B", "rad");
  add3("p_WE", "m");
  add3("p_WE_des", "m");
  for (int i = 0; i < 3; ++i) c.push_back("q_cmd." + std::to_string(i) + "[rad]");
  for (int i = 0; i < 3; ++i) c.push_back("q_meas." + std::to_string(i) + "[rad]");
  for (int i = 0; i < 3; ++i) c.push_back("q_dot_cmd." + std::to_string(i) + "[rad/s]");
  for (int i = 0; i < 4; ++i) c.push_back("omega_motor." + std::to_string(i) + "[rad/s]");
  c.push_back("thrust_cmd[N]");
  add3("rates_cmd", "rad/s");
  add3("wind_W", "m/s");
  add3("aero_force_W", "N");
  c.push_back("motor_saturated[-]");
  c.push_back("status");
  c.push_back("event");
  return c;
}

TelemetryRecorder::TelemetryRecorder(const std::string& path,
                                     const kinematics::DeltaKinematics& kin)
    : writer_(path, Columns()), kin_(kin) {}

void TelemetryRecorder::Row(const physics::TruthState& s, const TelemetryInputs& in,
                            const std::string& status, const std::string& events) {
  CsvWriter& w = writer_;
  auto add3 = [&w](const Eigen::Vector3d& v) {
    w.Add(v.x());
    w.Add(v.y());
    w.Add(v.z());
  };
  w.Add(s.t);
  add3(s.p_WB);
  w.Add(s.q_WB.w());
  w.Add(s.q_WB.x());
  w.Add(s.q_WB.y());
  w.Add(s.q_WB.z());
  add3(s.v_WB);
  add3(s.omega_B);
  add3(in.reference.p_WB);
  add3(in.reference.v_WB);
  // the flight computer's estimate beside the truth; the attitude error as the rotation vector
  // of q_WB^-1 q_WB,est (B)
  add3(in.estimate.p_WB);
  add3(in.estimate.v_WB);
  const Eigen::AngleAxisd error(s.q_WB.conjugate() * in.estimate.q_WB.normalized());
  add3(error.angle() * error.axis());
  add3(s.p_WE);
  add3(in.p_WE_des);
  // the desired end-effector's joint angles, solved only for the rows written
  const auto q_cmd = kin_.TryInverse(in.p_AE_des);
  add3(q_cmd ? *q_cmd : Eigen::Vector3d::Constant(std::nan("")));
  add3(in.servo_q_measured);
  add3(in.command.servo_velocity);
  for (int i = 0; i < 4; ++i) w.Add(s.motor_omega(i));
  w.Add(in.command.thrust);
  add3(in.command.body_rates);
  add3(s.wind_W);
  add3(s.aero_force_W);
  w.Add(in.motor_saturated ? 1.0 : 0.0);
  w.AddText(status);
  w.AddText(events);
  w.EndRow();
}

void TelemetryRecorder::Flush() { writer_.Flush(); }

void TelemetryRecorder::Commit() { writer_.Commit(); }

void TelemetryRecorder::Discard() noexcept { writer_.Discard(); }

}  // namespace deltabench::bench
