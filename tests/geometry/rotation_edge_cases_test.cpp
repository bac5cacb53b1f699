// Edge cases: identity, 180 degrees, w near 0, near-zero angles, and
// construction from invalid values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "midhmi/geometry/conversions.hpp"
#include "midhmi/geometry/frames.hpp"
#include "midhmi/geometry/interpolation.hpp"
#include "midhmi/geometry/so3.hpp"
#include "midhmi_test.hpp"
#include "thrown_message.hpp"

namespace midhmi {
namespace {

using V = Eigen::Vector3d;

TEST(RotationEdgeCases, IdentityHasZeroLogAndIdentityMatrix) {
  const Quatd q;
  EXPECT_EQ(q.wxyz(), Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_EQ(so3::log(q), V::Zero());
  EXPECT_EQ(q.matrix(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(so3::exp(V::Zero()).wxyz(), q.wxyz());
  EXPECT_EQ(so3::left_jacobian(V::Zero()), Eigen::Matrix3d::Identity());
}

TEST(RotationEdgeCases, HalfTurnHasAnglePi) {
  for (const V& axis : {V(1, 0, 0), V(0, 1, 0), V(0, 0, 1), V(1, 2, 3).normalized()}) {
    const Quatd q = Quatd::from_axis_angle(axis, M_PI);
    EXPECT_NEAR(q.w(), 0.0, 1e-16);
    const V phi = so3::log(q);
    EXPECT_NEAR(phi.norm(), M_PI, 1e-12);
    EXPECT_LT((phi.normalized().cwiseAbs() - axis.cwiseAbs()).norm(), 1e-12);
    EXPECT_TRUE(test::same_rotation(so3::exp(phi), q, 1e-12));
    // R(q) for a half turn: 2 u u^T - I.
    EXPECT_LT((q.matrix() - (2 * axis * axis.transpose() - Eigen::Matrix3d::Identity())).norm(), 1e-12);
    EXPECT_NEAR(so3::angle(q), M_PI, 1e-12);
    // J^-1 is regular at pi.
    EXPECT_TRUE(so3::right_jacobian_inverse(phi).allFinite());
  }
}

TEST(RotationEdgeCases, WNearZeroFromBothSides) {
  const V axis = V(0.3, -0.5, 0.8).normalized();
  for (const double angle : {M_PI - 1e-9, M_PI + 1e-9, M_PI - 1e-5, M_PI + 1e-5}) {
    const Quatd q = Quatd::from_axis_angle(axis, angle);
    const V phi = so3::log(q);
    // Past pi the same rotation is reached the short way round, angle 2 pi - angle.
    const double expected = angle <= M_PI ? angle : 2 * M_PI - angle;
    EXPECT_NEAR(phi.norm(), expected, 1e-12);
    EXPECT_TRUE(test::same_rotation(so3::exp(phi), q, 1e-12));
  }
  // canonical() at w == 0 is unique: the first non-zero vector component becomes positive.
  const Quatd a = Quatd::from_unit_wxyz(0, -1, 0, 0), b = Quatd::from_unit_wxyz(0, 1, 0, 0);
  EXPECT_EQ(a.canonical().wxyz(), b.canonical().wxyz());
}

TEST(RotationEdgeCases, NearZeroAnglesStayAccurate) {
  const V axis = V(1, -2, 0.5).normalized();
  for (const double angle : {1e-3, 1e-6, 1e-8, 1e-12, 1e-15}) {
    const V phi = angle * axis;
    const Quatd q = so3::exp(phi);
    EXPECT_NEAR(q.wxyz().norm(), 1.0, 1e-15);
    EXPECT_LT((so3::log(q) - phi).norm(), 1e-15 + 1e-12 * angle);
    EXPECT_NEAR(so3::angle(q), angle, 1e-15 + 1e-12 * angle);
    EXPECT_LT((so3::right_jacobian(phi) * so3::right_jacobian_inverse(phi) - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
  }
  // slerp between nearly equal rotations.
  const Quatd a = Quatd::from_axis_angle(axis, 0.4);
  const Quatd b = a * so3::exp(1e-10 * axis);
  EXPECT_TRUE(test::same_rotation(slerp(a, b, 0.5), a * so3::exp(0.5e-10 * axis), 1e-15));
}

TEST(RotationEdgeCases, SlerpTakesTheShortArc) {
  const Quatd a = Quatd::from_axis_angle(V::UnitZ(), 0.1);
  const Quatd b_far = Quatd::from_axis_angle(V::UnitZ(), 0.3);
  const Quatd b = Quatd::from_unit_wxyz(-b_far.w(), -b_far.x(), -b_far.y(), -b_far.z());  // same rotation
  EXPECT_TRUE(test::same_rotation(slerp(a, b, 0.5), Quatd::from_axis_angle(V::UnitZ(), 0.2), 1e-14));
}

TEST(RotationEdgeCases, ConstructionRejectsNonFiniteAndZeroNorm) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Quatd::from_wxyz(nan, 0, 0, 0), InputError);
  EXPECT_THROW(Quatd::from_wxyz(1, inf, 0, 0), InputError);
  EXPECT_THROW(Quatd::from_wxyz(0, 0, 0, 0), InputError);
  EXPECT_THROW(Quatd::from_wxyz(1e-300, 0, 0, 0), InputError);
  EXPECT_FALSE(Quatd::try_from_wxyz(0, 0, nan, 0).has_value());
  std::string message =
      test::thrown_message([&] { Quatd::from_wxyz(0, 0, 0, 0); });
  EXPECT_NE(message.find("zero norm"), std::string::npos) << message;
  message = test::thrown_message([&] { Quatd::from_wxyz(1, nan, 0, 0); });
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
  // Non-unit input is normalised.
  const Quatd q = Quatd::from_wxyz(2, 0, 0, 2);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), 3e-16);
  EXPECT_NEAR(q.z(), std::sqrt(0.5), 3e-16);
  EXPECT_THROW(from_xyzw(0.0, 0.0, 0.0, 0.0), InputError);
}

TEST(RotationEdgeCases, HandWorkedBodyToWorld) {
  // The paper's R(q) with q = world_q_hand a quarter turn about world z:
  // R = [[0,-1,0],[1,0,0],[0,0,1]], so the hand's x axis points along world y.
  const Quatd world_q_hand = Quatd::from_wxyz(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  Eigen::Matrix3d expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((world_q_hand.matrix() - expected).norm(), 1e-15);
  const V a_hand(2.0, 0.0, 0.5);
  const V a_world = world_from_body(world_q_hand, a_hand);
  EXPECT_LT((a_world - V(0.0, 2.0, 0.5)).norm(), 1e-15);
  // R^T(q) a (the paper's other form) goes the other way.
  EXPECT_LT((world_q_hand.matrix().transpose() * a_hand - V(0.0, -2.0, 0.5)).norm(), 1e-15);
}

}  // namespace
}  // namespace midhmi
