// deltabench kin: forward / inverse kinematics of the configured delta arm.

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "bench/cli/commands.h"
#include "bench/cli/options.h"
#include "bench/io/errors.h"
#include "bench/io/plot.h"
#include "bench/scenario/param_types.h"
#include "bench/scenario/scenario.h"
#include "kinematics/delta_kinematics.h"
#include "kinematics/delta_workspace.h"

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
double BoundaryDistance(const kinematics::DeltaKinematics& kin, const Eigen::Vector3d& p) {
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

void PrintDetails(std::ostream& out, const kinematics::DeltaKinematics& kin,
                  const Eigen::Vector3d& q, const Eigen::Vector3d& p) {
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

// The joint-limit reserve of every joint at p_AE, one line each.
void PrintReserveAt(std::ostream& out, const kinematics::DeltaGeometry& g,
                    const Eigen::Vector3d& p) {
  const std::optional<Eigen::Vector3d> q = kinematics::UnboundedInverse(g, p);
  if (!q) {
    out << "# at " << Row(p, 4) << " m: out of the arms' reach (no pose, even with the servo "
        << "bounds opened)\n";
    return;
  }
  const Eigen::Vector3d r = kinematics::JointReserves(g, *q);
  const double range = g.q_max - g.q_min;
  out << "# at " << Row(p, 4) << " m: q = " << Row(*q, 4) << " rad; joint-limit margin "
      << Fixed(r.minCoeff() * range, 4) << " rad = " << Fixed(100.0 * r.minCoeff(), 1)
      << " % of the range [" << Fixed(g.q_min, 3) << ", " << Fixed(g.q_max, 3) << "]"
      << (r.minCoeff() < 0.0 ? " (OUTSIDE the bounds)" : "") << "\n";
  for (int i = 0; i < 3; ++i) {
    out << "#   joint " << i << ": " << Fixed(std::min((*q)(i) - g.q_min, g.q_max - (*q)(i)), 4)
        << " rad to its nearest bound (" << Fixed(100.0 * r(i), 1) << " %)\n";
  }
}

int Workspace(std::ostream& out, const kinematics::DeltaGeometry& g, double reserve,
              const std::string& at, const std::string& plot) {
  if (!(reserve >= 0.0 && reserve < 0.5)) {
    throw InputError("deltabench kin --reserve " + FormatDouble(reserve) +
                     ": expected a fraction of the joint range in [0, 0.5)");
  }
  kinematics::WorkspaceScan scan;
  scan.reserve = reserve;
  const std::vector<kinematics::WorkspaceRow> rows = kinematics::WorkspaceTable(g, scan);
  out << "# workspace of the delta arm within its joint limits [" << Fixed(g.q_min, 3) << ", "
      << Fixed(g.q_max, 3) << "] rad: for each height z of the platform centre in A, the\n"
      << "# largest radius rho such that every point within rho of the arm's axis is reachable\n"
      << "# with every joint inside its bounds, and with every joint keeping " << Fixed(100.0 * reserve, 0)
      << " % of its range\n"
      << "# in reserve; the reserve on the axis (fraction of the range)\n";
  out << "z_m radius_m radius_reserve_m axis_reserve\n";
  double best_z = 0.0;
  double best = -1.0;
  for (const kinematics::WorkspaceRow& r : rows) {
    out << Fixed(r.z, 3) << " " << Fixed(r.radius, 4) << " " << Fixed(r.radius_reserve, 4) << " "
        << Fixed(r.axis_reserve.value_or(std::nan("")), 3) << "\n";
    if (r.radius_reserve > best) {
      best = r.radius_reserve;
      best_z = r.z;
    }
  }
  if (rows.empty()) {
    out << "# no height with the arm's axis inside the joint bounds\n";
  } else {
    out << "# widest with " << Fixed(100.0 * reserve, 0) << " % reserve: radius " << Fixed(best, 4)
        << " m at z = " << Fixed(best_z, 3) << " m\n";
  }
  if (!at.empty()) {
    Eigen::Vector3d p;
    try {
      p = ParseVec3(at);
    } catch (const std::invalid_argument&) {
      throw InputError("deltabench kin --at '" + at + "': expected three comma-separated numbers");
    }
    PrintReserveAt(out, g, p);
  }
  if (!plot.empty()) {
    PlotSpec spec;
    spec.title = "Delta arm: reachable lateral radius vs height";
    spec.note = "every joint inside its bounds, and keeping " + FormatDouble(100.0 * reserve) +
                " % of its range";
    spec.x_label = "height of the platform centre in A, z [m]";
    spec.y_label = "lateral radius [m]";
    PlotSeries inside{"within the joint bounds", {}, {}, {}, {}};
    PlotSeries kept{"with " + FormatDouble(100.0 * reserve) + " % reserve", {}, {}, {}, {}};
    for (const kinematics::WorkspaceRow& r : rows) {
      for (PlotSeries* s : {&inside, &kept}) {
        const double y = s == &inside ? r.radius : r.radius_reserve;
        s->x.push_back(r.z);
        s->y.push_back(y);
        s->lo.push_back(y);
        s->hi.push_back(y);
      }
    }
    spec.series = {inside, kept};
    if (WritePlot(spec, plot)) {
      out << "# wrote " << plot << "\n";
    } else {
      out << "# plot skipped: gnuplot is not installed (apt-get install gnuplot-nox)\n";
    }
  }
  return kExitOk;
}

}  // namespace

int KinCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& /*err*/) {
  CommandLine cl("kin");
  std::string config_path;
  std::vector<std::string> sets;
  std::string fk;
  std::string ik;
  bool workspace = false;
  double reserve = 0.15;
  std::string at;
  std::string plot;
  cl.options().add_options()("config", po::value(&config_path),
                             "scenario or vehicle file (default: built-in vehicle)")(
      "fk", po::value(&fk), "forward kinematics of servo angles q1,q2,q3 [rad]")(
      "ik", po::value(&ik), "inverse kinematics of platform position x,y,z [m] in frame A")(
      "workspace", po::bool_switch(&workspace),
      "the reachable lateral radius against height within the joint limits")(
      "reserve", po::value(&reserve), "--workspace: joint-range fraction to keep, default 0.15")(
      "at", po::value(&at), "--workspace: the joint-limit margin at x,y,z [m] in frame A")(
      "plot", po::value(&plot), "--workspace: also plot it to this PNG")(
      "set", po::value(&sets)->composing(), "override a key: --set arm.upper_arm=0.11");
  cl.positional().add("config", 1);
  const char* usage =
      "kin [CONFIG] (--fk q1,q2,q3 | --ik x,y,z | --workspace [--reserve R] [--at x,y,z] "
      "[--plot PNG]) [--set key=value ...]";
  if (!cl.Parse(args, out, usage,
                "Kinematics of the configured delta arm. The first output line is the answer as\n"
                "three numbers (p_AE in metres for --fk, q in radians for --ik); lines after it\n"
                "start with '#': the Jacobian, its condition number, the joint margin and the\n"
                "distance to the workspace boundary. q is the upper arm's angle below the\n"
                "horizontal; frame A has its origin at the arm base, z up.\n"
                "--workspace prints, for each height z, the largest lateral radius reachable\n"
                "with every joint inside its bounds and with every joint keeping --reserve of\n"
                "its range (docs/model.md, the arm), and with --at the margin at one point."))
    return kExitOk;
  if ((fk.empty() ? 0 : 1) + (ik.empty() ? 0 : 1) + (workspace ? 1 : 0) != 1) {
    cl.Fail("give exactly one of --fk, --ik or --workspace");
  }
  if (!workspace && (!at.empty() || !plot.empty())) cl.Fail("--at and --plot go with --workspace");

  const ScenarioConfig config = LoadScenario(config_path, sets);
  if (workspace) return Workspace(out, config.vehicle.arm.geometry, reserve, at, plot);
  const kinematics::DeltaKinematics kin(config.vehicle.arm.geometry);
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
  } catch (const kinematics::KinematicsError& e) {
    throw InputError("deltabench kin " + option + " " + (fk.empty() ? ik : fk) +
                     ": outside the workspace: " + e.what());
  }
  return kExitOk;
}

}  // namespace deltabench::bench
