#include <gtest/gtest.h>

#include <string>

#include "undergrowth/core/config.hpp"

namespace undergrowth {
namespace {

bool AnyStartsWith(const std::vector<std::string>& errors, const std::string& prefix) {
    for (const std::string& e : errors) {
        if (e.rfind(prefix, 0) == 0) return true;
    }
    return false;
}

TEST(Config, RavonDefaultsAreValid) {
    const Config c;
    EXPECT_TRUE(Validate(c).empty());
    EXPECT_DOUBLE_EQ(c.vehicle.length, 2.4);
    EXPECT_DOUBLE_EQ(c.vehicle.RearX(), -2.0);
    EXPECT_DOUBLE_EQ(c.vehicle.HalfWidth(), 0.7);
    EXPECT_DOUBLE_EQ(c.mount.z, 1.4);
    EXPECT_DOUBLE_EQ(c.scan.max_range, 20.0);
    EXPECT_NEAR(c.vehicle.ClimbLimit(), 0.785398, 1e-6);
    EXPECT_DOUBLE_EQ(c.NearGroundMax(), 0.3);
    EXPECT_DOUBLE_EQ(c.SkyMin(), 2.0);
}

TEST(Config, NegativeHeightNamesTheKey) {
    Config c;
    c.vehicle.height = -1.0;
    const auto errors = Validate(c);
    ASSERT_EQ(errors.size(), 1U);
    EXPECT_EQ(errors[0], "vehicle.height: must be > 0, got -1");
}

TEST(Config, ClimbLimitMustStayBelowNinetyDegrees) {
    Config c;
    c.vehicle.climb_limit_deg = 90.0;
    EXPECT_TRUE(AnyStartsWith(Validate(c), "vehicle.climb_limit_deg: must be in (0, 90)"));
    c.vehicle.climb_limit_deg = 89.0;
    EXPECT_TRUE(Validate(c).empty());
}

TEST(Config, NonFiniteValuesAreRejected) {
    Config c;
    c.scan.d_min = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(AnyStartsWith(Validate(c), "scan.d_min:"));
    c = Config();
    c.mount.x = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(AnyStartsWith(Validate(c), "mount.x: must be finite"));
}

TEST(Config, RelationsBetweenFieldsAreChecked) {
    Config c;
    c.scan.ground_band = 0.5;  // above the 0.3 m clearance: no NEAR_GROUND left
    EXPECT_TRUE(AnyStartsWith(Validate(c), "scan.ground_band:"));
    c = Config();
    c.scan.min_range = 30.0;
    EXPECT_TRUE(AnyStartsWith(Validate(c), "scan.min_range:"));
}

TEST(Config, FieldListCoversEverySection) {
    int count = 0;
    Config c;
    Config::Sections(c, [&count](const char*, auto& section) {
        using S = std::decay_t<decltype(section)>;
        S::Fields(section, [&count](auto&, const FieldInfo& f) {
            EXPECT_STRNE(f.key, "");
            EXPECT_STRNE(f.doc, "");
            ++count;
        });
    });
    EXPECT_GE(count, 25);
}

}  // namespace
}  // namespace undergrowth
