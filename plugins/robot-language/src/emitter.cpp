#include "emitter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace sortcell::robot_language {
namespace {

std::string position(const Eigen::Vector3d& p, double yaw) {
  char buf[128];
  const double deg = yaw * 180.0 / M_PI;
  if (std::abs(deg) < 0.05) {
    std::snprintf(buf, sizeof buf, "X %.3f Y %.3f Z %.3f", p.x(), p.y(), p.z());
  } else {
    std::snprintf(buf, sizeof buf, "X %.3f Y %.3f Z %.3f YAW %.1f", p.x(), p.y(), p.z(), deg);
  }
  return buf;
}

std::string speed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " V %.3f", std::clamp(v, 0.001, 2.0));
  return buf;
}

std::string fixed3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// A comment holds no line break, whatever a label contains.
std::string clean(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

}  // namespace

std::string emit_program(const Intention& in) {
  std::ostringstream out;
  const double travel_speed = in.speed;
  const double slow = std::max(0.01, in.speed * 0.5);  // the last few centimetres near objects
  out << "# sortcell program: " << in.tasks.size() << " pick-and-place task"
      << (in.tasks.size() == 1 ? "" : "s") << ", written by the robot-language backend\n"
      << "# Metres in the robot base frame (x forward, y left, z up), YAW in degrees;\n"
      << "# the gripper points down. Travel at z = " << fixed3(in.safe_height) << " m.\n";
  out << "CREAT P0\nSET P0 " << position(in.home, 0.0) << "  # home\n";
  int k = 0;
  for (const auto& task : in.tasks) {
    ++k;
    const int b = 10 * k;
    const double travel = std::max({in.safe_height, task.approach.z(), task.place_above.z()});
    const Eigen::Vector3d above_object(task.grasp.x(), task.grasp.y(), travel);
    const Eigen::Vector3d above_place(task.place.x(), task.place.y(), travel);
    // Place with the gripper turned as far as the arm turns, so its wrist need not roll.
    const double place_yaw = std::remainder(task.yaw + std::atan2(task.place.y(), task.place.x()) -
                                                std::atan2(task.grasp.y(), task.grasp.x()),
                                            2 * M_PI);
    out << "# task " << k << ": " << clean(task.label) << " (object " << task.object_id << ") -> "
        << clean(task.destination) << "\n";
    out << "CREAT P" << b + 1 << "\nSET P" << b + 1 << " " << position(task.grasp, task.yaw)
        << "  # grasp\n";
    if ((task.approach - task.grasp).head<2>().norm() < 1e-6) {
      out << "CREAT P" << b + 2 << "\nSET P" << b + 2 << " P" << b + 1 << "\nADD P" << b + 2
          << " Z " << fixed3(task.approach.z() - task.grasp.z())
          << "  # approach, above the grasp\n";
    } else {
      out << "CREAT P" << b + 2 << "\nSET P" << b + 2 << " " << position(task.approach, task.yaw)
          << "  # approach\n";
    }
    out << "CREAT P" << b + 3 << "\nSET P" << b + 3 << " " << position(above_object, task.yaw)
        << "  # above the object, travel height\n";
    out << "CREAT P" << b + 4 << "\nSET P" << b + 4 << " " << position(above_place, place_yaw)
        << "  # above the destination, travel height\n";
    out << "CREAT P" << b + 5 << "\nSET P" << b + 5 << " " << position(task.place_above, place_yaw)
        << "  # entering the destination from above\n";
    out << "CREAT P" << b + 6 << "\nSET P" << b + 6 << " " << position(task.place, place_yaw)
        << "  # release\n";
  }
  out << "INIT\nBEGIN\nMOVEP P0\n";
  k = 0;
  for (const auto& task : in.tasks) {
    ++k;
    const int b = 10 * k;
    const std::string fast = speed(travel_speed), careful = speed(slow);
    out << "# task " << k << ": pick the " << clean(task.label) << "\n"
        << "MOVEP P" << b + 3 << "\n"
        << "HAND OFF\n"
        << "MOVEL P" << b + 2 << fast << "\n"
        << "MOVEL P" << b + 1 << careful << "\n"
        << "HAND ON\n"
        << "MOVEL P" << b + 2 << careful << "  # lift\n"
        << "MOVEL P" << b + 3 << fast << "\n"
        << "# place it in the " << clean(task.destination) << "\n"
        << "MOVEP P" << b + 4 << "\n"
        << "MOVEL P" << b + 5 << fast << "\n"
        << "MOVEL P" << b + 6 << careful << "\n"
        << "HAND OFF\n"
        << "MOVEL P" << b + 5 << fast << "\n"
        << "MOVEL P" << b + 4 << fast << "\n";
  }
  out << "MOVEP P0\nEND\n";
  return out.str();
}

}  // namespace sortcell::robot_language
