#include <gtest/gtest.h>

#include <cmath>

#include "undergrowth/core/pose.hpp"

namespace undergrowth {
namespace {

TEST(Pose, RollPitchYawAndInverse) {
    const Pose p = Pose::FromXyzRpy(1.0, 2.0, 3.0, 0.1, -0.2, 0.7);
    EXPECT_NEAR(p.Yaw(), 0.7, 1e-12);
    const Pose i = p * p.Inverse();
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(i.r[k], k % 4 == 0 ? 1.0 : 0.0, 1e-12);
    const Vec3 q = p.Apply({1.0, 0.0, 0.0});
    const Vec3 back = p.Inverse().Apply(q);
    EXPECT_NEAR(back.x, 1.0, 1e-12);
    EXPECT_NEAR(back.y, 0.0, 1e-12);
}

TEST(Pose, TiltRemovesTheHeadingOnly) {
    const Pose p = Pose::FromXyzRpy(5.0, 0.0, 0.0, 0.1, 0.2, 1.3);
    const Pose tilt = p.Tilt();
    const Pose expected = Pose::FromXyzRpy(0.0, 0.0, 0.0, 0.1, 0.2, 0.0);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(tilt.r[k], expected.r[k], 1e-12);
    EXPECT_NEAR(tilt.Yaw(), 0.0, 1e-12);
}

TEST(Pose, CheckRigidNamesWhatIsWrong) {
    std::array<double, 16> m = Pose::FromXyzRpy(1, 2, 3, 0.1, 0.2, 0.3).Matrix();
    EXPECT_EQ(CheckRigid(m.data(), "pose"), "");
    m[0] = 2.0;
    EXPECT_EQ(CheckRigid(m.data(), "pose"), "pose: rotation part is not orthonormal (R^T R != I)");
    m = Pose{}.Matrix();
    m[3] = std::nan("");
    EXPECT_EQ(CheckRigid(m.data(), "pose"), "pose: must be finite");
    m = Pose{}.Matrix();
    m[12] = 1.0;
    EXPECT_EQ(CheckRigid(m.data(), "pose"), "pose: last row must be [0, 0, 0, 1]");
    m = Pose{}.Matrix();
    m[10] = -1.0;
    EXPECT_EQ(CheckRigid(m.data(), "pose"), "pose: rotation part is a reflection (det < 0)");
}

}  // namespace
}  // namespace undergrowth
