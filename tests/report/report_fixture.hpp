#pragma once
// A small session with every stream and a decoding of it whose errors are
// known: the report's tests check the page against those numbers.
#include <cmath>
#include <sstream>
#include <string>

#include "midhmi/io/csv.hpp"
#include "midhmi/io/recording.hpp"
#include "midhmi/report/decoded_csv.hpp"

namespace midhmi::report::test {

inline constexpr double kDuration = 6.0;
inline constexpr double kWindow = 0.075, kStep = 0.0375;

// True grasp force: a ramp during the grasp (2 to 4 s), zero at rest.
inline double true_force(double t) { return t >= 2.0 && t < 4.0 ? 5.0 + 5.0 * (t - 2.0) : 0.0; }

// The force sensor's 10 Hz samples interpolated linearly at t, as the
// metrics read them.
inline double sampled_force(double t) {
  const double i = std::floor(t * 10), a = t * 10 - i;
  return (1 - a) * true_force(i / 10.0) + a * true_force((i + 1) / 10.0);
}

// Motion capture's hand position at t.
inline Eigen::Vector3d hand_at(double t) { return {0.1 * t, 0.02 * std::sin(t), 0.05 * t * t / kDuration}; }

/// 64 channels in a 4 x 16 array at 2 kHz; during the grasp channel c
/// alternates between +(c + 1) and -(c + 1) µV (its RMS is c + 1), at rest
/// every channel alternates at 1 µV. Rest 0-2 s, CG 2-4 s, rest 4-6 s.
inline io::Recording recording(bool force = true, bool mocap = true, bool labels = true) {
  io::Recording r;
  r.subject = "S<1>";
  r.session = "session1";
  io::EmgStream e;
  e.rate_hz = 2000;
  e.layout = "4x16";
  const int n = int(kDuration * 2000);
  e.data.resize(n, 64);
  for (int k = 0; k < n; ++k) {
    const double t = k / 2000.0;
    e.t.push_back(t);
    const bool grasp = t >= 2.0 && t < 4.0;
    for (int c = 0; c < 64; ++c) e.data(k, c) = float((k % 2 ? -1 : 1) * (grasp ? c + 1 : 1));
  }
  r.emg = e;
  if (force) {
    io::ForceStream f;
    for (int k = 0; k <= int(kDuration * 10); ++k) {
      f.t.push_back(k / 10.0);
      f.value.push_back(true_force(k / 10.0));
    }
    r.force = f;
  }
  if (mocap) {
    io::MocapStream m;
    const int nm = int(kDuration * 100) + 1;
    m.position.resize(nm, 3);
    m.quat.resize(nm, 4);
    for (int k = 0; k < nm; ++k) {
      m.t.push_back(k / 100.0);
      const Eigen::Vector3d p = hand_at(k / 100.0);
      m.position.row(k) << p.x(), p.y(), p.z();
      m.quat.row(k) << 1, 0, 0, 0;
    }
    r.mocap = m;
  }
  if (labels) {
    io::LabelStream l;
    l.names = {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"};
    l.t_start = {0.0, 2.0, 4.0};
    l.t_end = {2.0, 4.0, kDuration};
    l.gesture = {0, 1, 0};
    r.labels = l;
  }
  return r;
}

/// The decoding as `midhmi decode` writes it: a window every 37.5 ms;
/// the debounced gesture is CG exactly where the window's centre lies in
/// the grasp, except `late` windows after the onset (a debounce delay);
/// the force estimate is the sensor's force at the window's centre plus 0.5 N;
/// the hand position is motion capture's plus a fixed offset (the
/// decoder's own origin), so that the displacements agree exactly.
inline std::string decoded_csv(int late = 3, const std::string& drop_column = "") {
  std::ostringstream out;
  std::vector<std::string> header = {"t", "window", "valid", "flags", "predicted", "gesture"};
  for (const char* c : {"Re", "CG", "SG", "LG", "HG", "PP", "TP", "LP"}) header.push_back(std::string("p_") + c);
  for (const char* c : {"force_estimate", "grip_force", "pose_valid", "hand_px", "hand_py", "hand_pz", "hand_qw",
                        "hand_qx", "hand_qy", "hand_qz"})
    header.push_back(c);
  std::vector<std::string> kept;
  for (const auto& h : header)
    if (h != drop_column) kept.push_back(h);
  io::CsvWriter csv(out, kept);
  int onset_seen = 0;
  for (long w = 0;; ++w) {
    const double t = kWindow + double(w) * kStep;
    if (t > kDuration - 1e-9) break;
    const double centre = t - kWindow / 2;
    const bool grasp = centre >= 2.0 && centre < 4.0;
    int gesture = 0;
    if (grasp && onset_seen++ >= late) gesture = 1;
    const Eigen::Vector3d p = hand_at(t) + Eigen::Vector3d(1, 2, 3);
    std::vector<double> row;
    for (const auto& h : header) {
      double v = 0;
      if (h == "t") v = t;
      else if (h == "window") v = double(w);
      else if (h == "valid" || h == "pose_valid" || h == "hand_qw") v = 1;
      else if (h == "predicted") v = grasp ? 1 : 0;
      else if (h == "gesture") v = gesture;
      else if (h == "p_Re") v = grasp ? 0.1 : 0.9;
      else if (h == "p_CG") v = grasp ? 0.9 : 0.1;
      else if (h == "force_estimate") v = gesture == 1 ? sampled_force(centre) + 0.5 : 0.0;
      else if (h == "grip_force") v = gesture == 1 ? 7.0 : 0.0;
      else if (h == "hand_px") v = p.x();
      else if (h == "hand_py") v = p.y();
      else if (h == "hand_pz") v = p.z();
      if (h != drop_column) row.push_back(v);
    }
    csv.row(row);
  }
  return out.str();
}

inline DecodedSession decoded(int late = 3) {
  return decoded_from_table(io::CsvTable::parse(decoded_csv(late), "decoded.csv"));
}

}  // namespace midhmi::report::test
