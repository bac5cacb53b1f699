#pragma once
// A recorded (or simulated) session in memory: every stream with its own
// timestamps on one session clock. The file format is HDF5
// (docs/recording-format.md, io/recording_file.hpp); this header is only
// the data, so that simulators, importers, the trainer and the decoder
// share one shape.
//
// Conventions: time in seconds (float64, one clock for the session), sEMG
// in microvolts, accelerations in m/s^2 (gravity included or removed, as the
// stream says), angular rates in rad/s, quaternions (w, x, y, z), positions
// in metres, forces in newtons. Samples are rows: data(i, c) is sample i of
// channel c.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "midhmi/core/imu.hpp"

namespace midhmi::io {

template <class T>
/// N x k samples in rows: data(i, c) is sample i of channel c.
using Rows = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The armband's sEMG.
struct EmgStream {
  std::vector<double> t;          ///< s, one per sample
  Rows<float> data;               ///< N x C, microvolts
  double rate_hz = 2000.0;        ///< nominal rate
  std::string layout;             ///< electrode grid "rows x columns", e.g. "4x16" (empty: unknown)
  double pitch_mm = 0.0;          ///< electrode pitch along the rows (0: unknown)
  int channels() const noexcept { return int(data.cols()); }  ///< columns of data
  std::size_t size() const noexcept { return t.size(); }  ///< samples
};

/// One IMU (the hand's or the forearm's). Any of acc, gyro, quat may be
/// empty (0 rows) when the device does not provide it.
struct ImuStream {
  std::vector<double> t;  ///< s, one per sample, strictly increasing
  Rows<double> acc;               ///< N x 3, m/s^2, body frame
  Rows<double> gyro;              ///< N x 3, rad/s, body frame
  Rows<double> quat;              ///< N x 4, imuworld_q_body (w, x, y, z)
  double rate_hz = 400.0;  ///< Hz, nominal
  GravityMode gravity = GravityMode::included;  ///< what acc holds
  std::size_t size() const noexcept { return t.size(); }  ///< samples
  bool has_acc() const noexcept { return acc.rows() > 0; }  ///< acc has rows
  bool has_gyro() const noexcept { return gyro.rows() > 0; }  ///< gyro has rows
  bool has_quat() const noexcept { return quat.rows() > 0; }  ///< quat has rows
};

/// Grasp force from a force sensor.
struct ForceStream {
  std::vector<double> t;  ///< s, one per sample, strictly increasing
  std::vector<double> value;      ///< N, newtons
  double rate_hz = 10.0;  ///< Hz, nominal
  std::size_t size() const noexcept { return t.size(); }  ///< samples
};

/// Motion capture of the hand.
struct MocapStream {
  std::vector<double> t;  ///< s, one per sample, strictly increasing
  Rows<double> position;          ///< N x 3, world_p_hand, m
  Rows<double> quat;              ///< N x 4, world_q_hand (w, x, y, z)
  double rate_hz = 100.0;  ///< Hz, nominal
  std::size_t size() const noexcept { return t.size(); }  ///< samples
};

/// Gesture labels as intervals [t_start, t_end).
struct LabelStream {
  /// Interval starts and ends, s.
  ///@{
  std::vector<double> t_start, t_end;
  ///@}
  std::vector<int> gesture;        ///< index into names
  std::vector<std::string> names;  ///< e.g. Re, CG, SG, LG, HG, PP, TP, LP
  std::size_t size() const noexcept { return gesture.size(); }  ///< intervals
  /// The label index at time t, or -1 outside every interval.
  int at(double t) const noexcept {
    for (std::size_t i = 0; i < gesture.size(); ++i)
      if (t >= t_start[i] && t < t_end[i]) return gesture[i];
    return -1;
  }
};

/// Extra ground truth of simulated sessions (absent in real recordings):
/// named series on their own timestamps, and named constants.
struct TruthStream {
  std::vector<double> t;  ///< s, the series' timestamps
  std::map<std::string, Rows<double>> series;       ///< name -> N x k (e.g. "hand_stationary" N x 1)
  std::map<std::string, std::vector<double>> constants;  ///< name -> values (e.g. "q_offset" [4])
  std::size_t size() const noexcept { return t.size(); }  ///< timestamps of the series
};

/// One session: the streams present (each optional) and its description.
struct Recording {
  /// Who, which session, which device, and free-form notes.
  ///@{
  std::string subject, session, device, notes;
  ///@}
  std::optional<EmgStream> emg;  ///< the armband's sEMG
  /// The hand's and the forearm's IMU.
  ///@{
  std::optional<ImuStream> hand_imu, forearm_imu;
  ///@}
  std::optional<ForceStream> force;  ///< grasp force sensor
  std::optional<MocapStream> mocap;  ///< motion capture of the hand
  std::optional<LabelStream> labels;  ///< gesture intervals
  std::optional<TruthStream> truth;  ///< simulated ground truth
};

}  // namespace midhmi::io
