#include "midhmi/sim/session_plan.hpp"

#include <algorithm>
#include <cmath>

#include "midhmi/geometry/so3.hpp"

namespace midhmi::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::VectorXd vec(std::initializer_list<double> x) {
  Eigen::VectorXd r(Eigen::Index(x.size()));
  Eigen::Index i = 0;
  for (double e : x) r[i++] = e;
  return r;
}

// The home pose: wrist 35 cm in front of the body, forearm pointing forward (x) and level.
const Eigen::Vector3d kHome(0.35, 0.0, 1.0);

}  // namespace

SessionPlan::SessionPlan(const PlanOptions& o, int grasps, Rng& rng) {
  auto u = [&] { return rng.uniform(-1.0, 1.0); };
  auto level = [&] { return rng.uniform(0.35, 1.0); };
  arm_ = Keyframes(vec({kHome.x(), kHome.y(), kHome.z(), 0, 0, 0}));
  std::vector<int> order;
  for (int r = 0; r < o.repetitions; ++r)
    for (int g = 1; g <= grasps; ++g) order.push_back(g);
  shuffle(order, rng);

  double t = 0;
  for (int g : order) {
    t += o.rest_s;
    const double onset = t, release = t + o.grasp_s;
    trials_.push_back({g, onset, release});
    // Force: rise to a first level, wander between levels, fall at the release.
    force_.move(onset, o.ramp_s, vec({level()}));
    for (double s = onset + o.ramp_s + 1.5; s + 1.5 < release - o.ramp_s; s += 2.0) force_.move(s, 1.0, vec({level()}));
    force_.move(release - o.ramp_s, o.ramp_s, vec({0.0}));
    // Motion: alternate reaches and wrist turns, each followed by a still hold.
    bool reach = true;
    for (double s = onset + o.ramp_s; s + o.segment_s <= release - o.ramp_s; s += o.segment_s, reach = !reach) {
      if (reach || !o.free_wrist) {
        // Drawn one by one: the order of a constructor's arguments is unspecified.
        Eigen::Vector3d target, turn;
        for (int i = 0; i < 3; ++i) target[i] = u();
        for (int i = 0; i < 3; ++i) turn[i] = u();
        target = kHome + o.reach_m * target.cwiseProduct(Eigen::Vector3d(0.6, 1.0, 0.6));
        turn = turn.cwiseProduct(Eigen::Vector3d(0.15, 0.3, 0.5));  // the forearm follows the reach
        arm_.move(s, o.move_s, vec({target.x(), target.y(), target.z(), turn.x(), turn.y(), turn.z()}));
      } else {
        wrist_.move(s, o.move_s, vec({o.max_pronation_deg * kDeg * u(), o.max_flexion_deg * kDeg * u(),
                                      o.max_deviation_deg * kDeg * u()}));
      }
    }
    // Back home and neutral during the release and the next rest.
    arm_.move(release, std::min(1.0, o.rest_s / 2), vec({kHome.x(), kHome.y(), kHome.z(), 0, 0, 0}));
    if (wrist_.last().norm() > 0) wrist_.move(release, std::min(1.0, o.rest_s / 2), vec({0, 0, 0}));
    t = release;
  }
  duration_ = t + o.rest_s;
}

int SessionPlan::gesture_at(double t) const noexcept {
  for (const auto& tr : trials_)
    if (t >= tr.onset && t < tr.release) return tr.gesture;
  return 0;
}

double SessionPlan::force_fraction(double t) const { return std::max(0.0, force_.at(t)[0]); }

WristAngles SessionPlan::wrist(double t) const {
  const Eigen::VectorXd w = wrist_.at(t);
  return {w[0], w[1], w[2]};
}

Eigen::Vector3d SessionPlan::wrist_position(double t) const { return arm_.at(t).head<3>(); }

Quatd SessionPlan::world_q_forearm(double t) const { return so3::exp(Eigen::Vector3d(arm_.at(t).tail<3>())); }

Quatd forearm_q_hand(const WristAngles& w) {
  return Quatd::from_axis_angle(Eigen::Vector3d::UnitX(), w.pronation) *
         Quatd::from_axis_angle(Eigen::Vector3d::UnitY(), w.flexion) *
         Quatd::from_axis_angle(Eigen::Vector3d::UnitZ(), w.deviation);
}

}  // namespace midhmi::sim
