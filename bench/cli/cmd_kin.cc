// deltabench kin: forward / inverse kinematics of the configured delta arm.

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario.h"
#include "control/delta_kinematics.h"

namespace deltabench::bench {
namespace {

std::string Fixed(double v, int decimals = 9) {
  char buf[64];
  // + 0.0 turns -0 into 0, so that "-0.000000000" is never printed
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v + 0.0);
  return buf;
}

std::string Row(const Eigen::Vector3d& v, int decimals = 9) {
  return Fixed(v.x(), decimals) + " " + Fixed(v.y(), decimals) + " " + Fixed(v.z(), decimals);
}

// Distance [m] from p to the workspace boundary: the smallest bisected distance along 26
// directions (faces, edges and corners of a cube). An estimate from above, within 1e-5 m.
double BoundaryDistance(const control::DeltaKinematics& kin, const Eigen::Vector3d& p) {
  double best = 1.0;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
        double lo = 0.0;
        double hi = best;
        if (kin.InWorkspace(p + hi * d)) continue;  // farther than the current best
        while (hi - lo > 1e-6) {
          const double mid = 0.5 * (lo + hi);
          (kin.InWorkspace(p + mid * d) ? lo : hi) = mid;
        }
        best = std::min(best, hi);
      }
    }
  }
  return best;
}

void PrintDetails(std::ostream& out, const control::DeltaKinematics& kin, const Eigen::Vector3d& q,
                  const Eigen::Vector3d& p) {
  out << "# q [rad]:       " << Row(q) << "\n";
  out << "# p_AE [m]:      " << Row(p) << "   (frame A: arm base, axes of the body, z up)\n";
  if (const auto J = kin.TryJacobian(q)) {
    out << "# Jacobian dp_AE/dq [m/rad]:\n";
    for (int r = 0; r < 3; ++r) out << "#   " << Row(J->row(r).transpose(), 6) << "\n";
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(*J);
    const Eigen::Vector3d s = svd.singularValues();
    out << "# condition number: " << Fixed(s(0) / s(2), 3) << "  (singular values " << Row(s, 6)
        << " m/rad)\n";
  } else {
    out << "# Jacobian: singular configuration\n";
  }
  out << "# joint margin: " << Fixed(kin.JointMargin(q), 6) << " rad to the nearest servo bound ["
      << Fixed(kin.geometry().q_min, 3) << ", " << Fixed(kin.geometry().q_max, 3) << "]\n";
  out << "# distance to the workspace boundary: " << Fixed(BoundaryDistance(kin, p), 5) << " m\n";
}

}  // namespace

int KinCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("kin");
  std::string config_path;
  std::vector<std::string> sets;
  std::string fk;
  std::string ik;
  cl.options().add_options()("config", po::value(&config_path),
                             "scenario or vehicle file (default: built-in vehicle)")(
      "fk", po::value(&fk), "forward kinematics of servo angles q1,q2,q3 [rad]")(
      "ik", po::value(&ik), "inverse kinematics of platform position x,y,z [m] in frame A")(
      "set", po::value(&sets)->composing(), "override a key: --set arm.upper_arm=0.11");
  cl.positional().add("config", 1);
  const char* usage = "kin [CONFIG] (--fk q1,q2,q3 | --ik x,y,z) [--set key=value ...]";
  if (!cl.Parse(args, out, usage,
                "Kinematics of the configured delta arm. The first output line is the answer as\n"
                "three numbers (p_AE in metres for --fk, q in radians for --ik); lines after it\n"
                "start with '#': the Jacobian, its condition number, the joint margin and the\n"
                "distance to the workspace boundary. q is the upper arm's angle below the\n"
                "horizontal; frame A has its origin at the arm base, z up."))
    return kExitOk;
  if (fk.empty() == ik.empty()) cl.Fail("give exactly one of --fk or --ik");

  const ScenarioConfig config = LoadScenario(config_path, sets);
  const control::DeltaKinematics kin(config.vehicle.arm.geometry);
  const std::string option = fk.empty() ? "--ik" : "--fk";
  Eigen::Vector3d in;
  try {
    in = ParseVec3(fk.empty() ? ik : fk);
  } catch (const std::invalid_argument& e) {
    throw InputError("deltabench kin " + option + " '" + (fk.empty() ? ik : fk) +
                     "': expected three comma-separated numbers");
  }
  try {
    if (!fk.empty()) {
      const Eigen::Vector3d p = kin.Forward(in);
      out << Row(p) << "\n";
      PrintDetails(out, kin, in, p);
    } else {
      const Eigen::Vector3d q = kin.Inverse(in);
      out << Row(q) << "\n";
      PrintDetails(out, kin, q, in);
    }
  } catch (const control::KinematicsError& e) {
    throw InputError("deltabench kin " + option + " " + (fk.empty() ? ik : fk) +
                     ": outside the workspace: " + e.what());
  }
  return kExitOk;
}

}  // namespace deltabench::bench
