#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "map_helpers.hpp"
#include "undergrowth/memory/layers.hpp"

namespace undergrowth::memory {
namespace {

using testing::FrameBuilder;
using testing::PartAt;
using testing::SummaryAt;

std::vector<float> LayerOf(const GridMap& m, const char* name) {
    std::vector<float> out(static_cast<std::size_t>(m.Size() * m.Size()));
    Layer(m, name, out.data());
    return out;
}

TEST(GridMap, DefaultsAreRavonsAndSmall) {
    GridMap m{Config()};
    EXPECT_EQ(m.Size(), 200);
    EXPECT_DOUBLE_EQ(m.Resolution(), 0.2);
    EXPECT_EQ(m.ElementFields(), 5);
    EXPECT_EQ(m.Voxels(), 10);
    EXPECT_LT(m.Bytes(), 16u << 20U);
}

TEST(GridMap, PlacesTheRobotInTheCentreElementAlignedToWholeMetres) {
    GridMap m{Config()};
    m.Recentre(3.3, -7.9);
    EXPECT_DOUBLE_EQ(m.Origin().x, 3.0 - 20.0);
    EXPECT_DOUBLE_EQ(m.Origin().y, -8.0 - 20.0);
    Index idx;
    ASSERT_TRUE(m.IndexOf(3.3, -7.9, &idx));
    EXPECT_EQ(idx.col / 5, 20);
    EXPECT_EQ(idx.row / 5, 20);
    EXPECT_FALSE(m.IndexOf(-17.01, 0.0, &idx));
    EXPECT_TRUE(m.IndexOf(-16.99, -27.99, &idx));
}

TEST(GridMap, NoOscillationWhenTheRobotDithersAtTheBorder) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    const Vec3 origin = m.Origin();
    for (int k = 0; k < 20; ++k) {
        EXPECT_EQ(m.Recentre(k % 2 ? 1.05 : 0.95, 0.5), 0);  // inside the 1.2 m centre area
    }
    EXPECT_DOUBLE_EQ(m.Origin().x, origin.x);
    EXPECT_EQ(m.Recentre(1.15, 0.5), 1);  // beyond the 0.1 m margin: one element
    EXPECT_DOUBLE_EQ(m.Origin().x, origin.x + 1.0);
    EXPECT_EQ(m.Recentre(1.05, 0.5), 0);  // back inside the new centre area's margin
}

TEST(GridMap, ScrollKeepsWhatStaysInsideAndWrapsModulo) {
    GridMap m{Config()};
    m.Recentre(0.0, 0.0);
    FrameBuilder f;
    f.Ground(5.1, 5.1, 0.25)
        .Object(5.3, 5.1, 1.0, Obstacle::kInsurmountable, 1)
        .Object(5.3, 5.1, 1.5, Obstacle::kInsurmountable, 1);
    m.Insert(f.Frame());
    // Drive 60 m east in 1 m steps and back: the storage offset wraps around more than once.
    for (int k = 1; k <= 12; ++k) m.Recentre(1.0 * k, 0.0);
    EXPECT_EQ(SummaryAt(m, 5.3, 5.1).type, Obstacle::kInsurmountable);  // still inside
    for (int k = 13; k <= 60; ++k) m.Recentre(1.0 * k, 0.0);
    EXPECT_FALSE(SummaryAt(m, 45.3, 5.1).known);  // fields that wrapped were cleared
    for (int k = 59; k >= 0; --k) m.Recentre(1.0 * k, 0.0);
    EXPECT_FALSE(SummaryAt(m, 5.3, 5.1).known);  // it left the map on the way: forgotten
}

TEST(GridMap, MovedInStepsEqualsBuiltDirectlyOnTheOverlap) {
    FrameBuilder f;
    for (int i = -30; i <= 30; ++i) {
        for (int j = -30; j <= 30; j += 3) f.Ground(0.37 * i, 0.41 * j, 0.01 * i);
        f.Object(0.37 * i, 3.0, 0.5 + 0.01 * i, i % 2 ? Obstacle::kTactile : Obstacle::kVegetation,
                 i);
    }
    GridMap stepped{Config()};
    stepped.Recentre(0.0, 0.0);
    stepped.Insert(f.Frame());
    for (int k = 1; k <= 7; ++k) stepped.Recentre(0.9 * k, -0.8 * k);
    GridMap direct{Config()};
    direct.Recentre(0.9 * 7, -0.8 * 7);
    ASSERT_DOUBLE_EQ(stepped.Origin().x, direct.Origin().x);
    ASSERT_DOUBLE_EQ(stepped.Origin().y, direct.Origin().y);
    direct.Insert(f.Frame());
    for (const char* layer : {"elevation", "obstacle", "rating", "top", "known"}) {
        const auto a = LayerOf(stepped, layer);
        const auto b = LayerOf(direct, layer);
        for (std::size_t k = 0; k < a.size(); ++k) {
            if (std::isnan(a[k])) {
                EXPECT_TRUE(std::isnan(b[k])) << layer << " " << k;
            } else {
                EXPECT_EQ(a[k], b[k]) << layer << " " << k;
            }
        }
    }
}

TEST(GridMap, AJumpLongerThanTheMapClearsIt) {
    GridMap m{Config()};
    m.Recentre(0.0, 0.0);
    FrameBuilder f;
    f.Object(2.0, 2.0, 1.0, Obstacle::kTactile, 0);
    m.Insert(f.Frame());
    EXPECT_GT(m.Recentre(500.0, 0.0), 0);
    for (float v : LayerOf(m, "known")) EXPECT_EQ(v, 0.0F);
    EXPECT_DOUBLE_EQ(m.Origin().x, 480.0);
}

TEST(GridMap, NewerGroundEvidenceUpdatesOlder) {
    GridMap m{Config()};
    FrameBuilder a;
    a.Ground(1.1, 1.1, 0.5);
    m.Insert(a.Frame());
    Index idx;
    ASSERT_TRUE(m.IndexOf(1.1, 1.1, &idx));
    EXPECT_FLOAT_EQ(m.At(idx).ground.elevation, 0.5F);  // the first scan sets it
    FrameBuilder b;
    b.Ground(1.1, 1.1, 1.5);
    m.Insert(b.Frame());
    EXPECT_NEAR(m.At(idx).ground.elevation, 0.5F + 0.3F * 1.0F, 1e-6F);  // then 30 % per scan
    EXPECT_EQ(m.At(idx).ground.scans, 2);
}

// A field flagged NEGATIVE (an unseen floor) at (3.1, 0.1), on level ground around it.
GridMap MapWithUnseenFloor() {
    GridMap m{Config()};
    FrameBuilder a;
    for (int k = -5; k <= 5; ++k) a.Ground(3.1 + 0.2 * k, 0.5);  // the ground around
    a.Add(3.1, 0.1, -0.05, PointClass::kGround, Obstacle::kNegative, 0, 0.0);
    m.Insert(a.Frame());
    return m;
}

TEST(GridMap, GroundSeenLaterRefutesANegativeVerdict) {
    GridMap m = MapWithUnseenFloor();
    ASSERT_FALSE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty());
    FrameBuilder two;  // two returns are not enough
    two.Ground(3.05, 0.05).Ground(3.15, 0.15);
    m.Insert(two.Frame());
    EXPECT_FALSE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty());
    FrameBuilder three;  // three level with the ground around clear it
    three.Ground(3.05, 0.05).Ground(3.15, 0.15).Ground(3.1, 0.1);
    m.Insert(three.Frame());
    EXPECT_TRUE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty());
    EXPECT_EQ(SummaryAt(m, 3.1, 0.1).type, Obstacle::kNone);
}

TEST(GridMap, AFloorDeeperThanHalfAStepKeepsTheNegativeVerdict) {
    GridMap m = MapWithUnseenFloor();
    FrameBuilder floor;  // 0.3 m below the ground around: a hole's floor
    floor.Ground(3.05, 0.05, -0.3).Ground(3.15, 0.15, -0.3).Ground(3.1, 0.1, -0.3);
    m.Insert(floor.Frame());
    EXPECT_FALSE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty());
    FrameBuilder both;  // nor is it refuted by a scan that also flags it
    both.Ground(3.05, 0.05).Ground(3.15, 0.15).Ground(3.1, 0.1);
    both.Add(3.12, 0.12, 0.0, PointClass::kGround, Obstacle::kNegative, 0, 0.0);
    m.Insert(both.Frame());
    EXPECT_FALSE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty());
}

// Seen from afar, a panned scan puts one return into a field: the returns of several scans add up.
TEST(GridMap, LevelGroundOfSeveralScansAddsUpToRefuteANegativeVerdict) {
    GridMap m = MapWithUnseenFloor();
    for (int scan = 0; scan < 2; ++scan) {
        FrameBuilder one;
        one.Ground(3.1, 0.1);
        m.Insert(one.Frame());
        EXPECT_FALSE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty()) << "after scan " << scan;
    }
    FrameBuilder third;
    third.Ground(3.1, 0.1);
    m.Insert(third.Frame());
    EXPECT_TRUE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty());
}

TEST(GridMap, TheHoleSeenAgainOrItsFloorStartTheRefutationOver) {
    for (const bool flag : {true, false}) {
        GridMap m = MapWithUnseenFloor();
        for (int scan = 0; scan < 2; ++scan) {
            FrameBuilder one;
            one.Ground(3.1, 0.1);
            m.Insert(one.Frame());
        }
        FrameBuilder again;  // the hole flagged again, or a return on its floor 0.3 m down
        if (flag) {
            again.Add(3.1, 0.1, 0.0, PointClass::kGround, Obstacle::kNegative, 0, 0.0);
        } else {
            again.Ground(3.1, 0.1, -0.3);
        }
        m.Insert(again.Frame());
        for (int scan = 0; scan < 2; ++scan) {
            FrameBuilder one;
            one.Ground(3.1, 0.1);
            m.Insert(one.Frame());
            EXPECT_FALSE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty())
                << (flag ? "flagged" : "floor") << ", then scan " << scan;
        }
        FrameBuilder third;
        third.Ground(3.1, 0.1);
        m.Insert(third.Frame());
        EXPECT_TRUE(PartAt(m, 3.1, 0.1, Slot::kNegative).Empty()) << (flag ? "flagged" : "floor");
    }
}

// A STEP part at (3.1, 0.1) over ground seen in every field within a metre at height z(x, y)
// with slope `slope` [rad], except where `seen` says no.
template <class Height, class Seen>
GridMap MapWithStep(Height z, Seen seen, double slope = 0.0) {
    GridMap m{Config()};
    m.Recentre(0.0, 0.0);
    FrameBuilder f;
    for (int i = -5; i <= 5; ++i) {
        for (int j = -5; j <= 5; ++j) {
            const double x = 3.1 + 0.2 * i;
            const double y = 0.1 + 0.2 * j;
            if (!seen(x, y)) continue;
            f.Ground(x, y, z(x, y));
            f.slope.back() = static_cast<float>(slope);
        }
    }
    // Two returns on its face: one critical return alone is no wall (map.critical_votes).
    f.Object(3.1, 0.1, 0.4, Obstacle::kStep, 0, z(3.1, 0.1))
        .Object(3.1, 0.1, 0.3, Obstacle::kStep, 0, z(3.1, 0.1));
    m.Insert(f.Frame());
    return m;
}

TEST(GridMapStep, AStepOverLevelGroundIsStructureToBeTested) {
    const auto level = [](double, double) { return 0.0; };
    const auto all = [](double, double) { return true; };
    const FieldSummary f = SummaryAt(MapWithStep(level, all), 3.1, 0.1);
    EXPECT_TRUE(f.type == Obstacle::kTactile || f.type == Obstacle::kVegetation)
        << static_cast<int>(f.type);
    EXPECT_LT(f.rating, 1.0F);
    // On a 20 degree slope the ground within a metre rises 0.36 m: still level, by its slope.
    const double t = std::tan(20.0 * M_PI / 180.0);
    const auto hill = [t](double x, double) { return t * x; };
    EXPECT_NE(SummaryAt(MapWithStep(hill, all, 20.0 * M_PI / 180.0), 3.1, 0.1).type,
              Obstacle::kStep);
    // The same rise on ground said to be flat is a step.
    EXPECT_EQ(SummaryAt(MapWithStep(hill, all, 0.0), 3.1, 0.1).type, Obstacle::kStep);
}

TEST(GridMapStep, AStepStaysWhereTheGroundStepsOrIsUnseenBesideIt) {
    const auto all = [](double, double) { return true; };
    const auto ledge = [](double x, double) { return x > 3.3 ? 0.5 : 0.0; };  // 0.3 m away
    EXPECT_EQ(SummaryAt(MapWithStep(ledge, all), 3.1, 0.1).type, Obstacle::kStep);
    const auto level = [](double, double) { return 0.0; };
    const auto ditch = [](double x, double) { return x > 2.9 || x < 2.5; };  // its floor unseen
    EXPECT_EQ(SummaryAt(MapWithStep(level, ditch), 3.1, 0.1).type, Obstacle::kStep);
}

TEST(GridMapGrouping, FieldsOfOneClusterOfOneScanAreOneObject) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder f;
    f.Object(2.1, 2.1, 1.0, Obstacle::kTactile, 4)
        .Object(2.5, 2.1, 1.0, Obstacle::kTactile, 4)
        .Object(2.9, 2.9, 1.0, Obstacle::kTactile, 4);  // not even neighbours
    m.Insert(f.Frame());
    const auto a = SummaryAt(m, 2.1, 2.1).object;
    EXPECT_GE(a, 0);
    EXPECT_EQ(SummaryAt(m, 2.5, 2.1).object, a);
    EXPECT_EQ(SummaryAt(m, 2.9, 2.9).object, a);
}

TEST(GridMapGrouping, MergingStaysWithinOneElement) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder f;
    f.Object(2.9, 2.1, 1.0, Obstacle::kTactile, 4).Object(3.1, 2.1, 1.0, Obstacle::kTactile, 4);
    m.Insert(f.Frame());
    EXPECT_NE(SummaryAt(m, 2.9, 2.1).object, SummaryAt(m, 3.1, 2.1).object);
}

TEST(GridMapGrouping, NeighboursFromDifferentScansGroupWhenTheyAgree) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder a;
    a.Object(2.1, 2.1, 1.0, Obstacle::kTactile, 0).Object(2.1, 2.7, 1.0, Obstacle::kTactile, 1);
    m.Insert(a.Frame());
    EXPECT_NE(SummaryAt(m, 2.1, 2.1).object, SummaryAt(m, 2.1, 2.7).object);  // two clusters
    FrameBuilder b;
    b.Object(2.3, 2.1, 1.0, Obstacle::kTactile, 0)             // agrees with its neighbour: grouped
        .Object(2.3, 2.7, 1.0, Obstacle::kInsurmountable, 1);  // disagrees: not grouped
    m.Insert(b.Frame());
    EXPECT_EQ(SummaryAt(m, 2.3, 2.1).object, SummaryAt(m, 2.1, 2.1).object);
    EXPECT_NE(SummaryAt(m, 2.3, 2.7).object, SummaryAt(m, 2.1, 2.7).object);
}

TEST(GridMapGrouping, TraversableAndObstacleStructureNeverMergeAndStackInOneField) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder a;
    a.Ground(2.1, 2.1).Object(2.1, 2.1, 0.4, Obstacle::kVegetation, 0);
    m.Insert(a.Frame());
    FrameBuilder b;
    b.Object(2.3, 2.1, 0.4, Obstacle::kTactile, 0)          // neighbour, other kind: never merged
        .Object(2.1, 2.1, 1.2, Obstacle::kOverhanging, 1);  // above the grass in the same field
    m.Insert(b.Frame());
    EXPECT_NE(PartAt(m, 2.3, 2.1, Slot::kSolid).object, -1);
    EXPECT_NE(m.Root(PartAt(m, 2.3, 2.1, Slot::kSolid).object),
              m.Root(PartAt(m, 2.1, 2.1, Slot::kVegetation).object));
    const ObjectPart& grass = PartAt(m, 2.1, 2.1, Slot::kVegetation);
    const ObjectPart& branch = PartAt(m, 2.1, 2.1, Slot::kOverhang);
    ASSERT_FALSE(grass.Empty());
    ASSERT_FALSE(branch.Empty());
    EXPECT_NE(m.Root(grass.object), m.Root(branch.object));
    Index idx;
    ASSERT_TRUE(m.IndexOf(2.1, 2.1, &idx));
    EXPECT_FLOAT_EQ(m.Bottom(m.At(idx), branch), 1.2F);
    EXPECT_FLOAT_EQ(m.Top(m.At(idx), grass), 0.4F);
    EXPECT_EQ(SummaryAt(m, 2.1, 2.1).type, Obstacle::kOverhanging);  // the worst part
}

TEST(GridMapGrouping, AnOverhangStartingAtTheTopOfABushIsTheBushsFringe) {
    // One scan sees a bush's body 0.3-1.5 m, another its bulging fringe at 0.9-1.0 m with free
    // space beneath (OVERHANGING): the fringe overhangs nothing, the field is the bush.
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder a;
    a.Ground(2.1, 2.1)
        .Object(2.1, 2.1, 0.3, Obstacle::kTactile, 0)
        .Object(2.1, 2.1, 1.5, Obstacle::kTactile, 0);
    m.Insert(a.Frame());
    FrameBuilder b;
    b.Object(2.1, 2.1, 0.9, Obstacle::kOverhanging, 1)
        .Object(2.1, 2.1, 1.0, Obstacle::kOverhanging, 1);
    m.Insert(b.Frame());
    ASSERT_FALSE(PartAt(m, 2.1, 2.1, Slot::kOverhang).Empty());  // kept, as evidence
    EXPECT_EQ(SummaryAt(m, 2.1, 2.1).type, Obstacle::kTactile);
    EXPECT_FALSE(IsCritical(SummaryAt(m, 2.1, 2.1).type));
    // Starting more than a voxel above the bush's top, it overhangs: critical.
    FrameBuilder c;
    c.Ground(3.1, 2.1).Object(3.1, 2.1, 0.5, Obstacle::kVegetation, 2);
    m.Insert(c.Frame());
    FrameBuilder d;
    d.Object(3.1, 2.1, 0.95, Obstacle::kOverhanging, 3);
    m.Insert(d.Frame());
    EXPECT_EQ(SummaryAt(m, 3.1, 2.1).type, Obstacle::kOverhanging);
}

TEST(GridMapGrouping, ALowBranchOverTallGrassIsNotTheGrassTop) {
    // Tall grass 0.6 m under a branch at 0.9-1.0 m: some scans joined branch returns to the
    // grass (VEGETATION at 0.95 m, lifting the grass's top to the branch), others saw the
    // branch alone, OVERHANGING. Thin and called critical by all its scans: a branch.
    auto field = [](int votes, double top) {
        GridMap m{Config()};
        m.Recentre(0.5, 0.5);
        FrameBuilder grass;
        grass.Ground(2.1, 2.1)
            .Object(2.1, 2.1, 0.6, Obstacle::kVegetation, 0)
            .Object(2.1, 2.1, 0.95, Obstacle::kVegetation, 0);
        m.Insert(grass.Frame());
        for (int k = 0; k < votes; ++k) {
            FrameBuilder branch;
            branch.stamp = 0.1 * (k + 1);
            branch.Object(2.1, 2.1, 0.9, Obstacle::kOverhanging, 1)
                .Object(2.1, 2.1, top, Obstacle::kOverhanging, 1);
            m.Insert(branch.Frame());
        }
        return SummaryAt(m, 2.1, 2.1).type;
    };
    const int votes = Config().map.branch_votes;
    // Two returns a scan: (votes + 1) / 2 scans give at least `votes` critical returns.
    EXPECT_EQ(field((votes + 1) / 2, 1.0), Obstacle::kOverhanging);
    // One scan's two returns: too few votes for a branch, it rests on the grass (a bush's
    // fringe, above).
    EXPECT_EQ(field(1, 1.0), Obstacle::kVegetation);
    // Thicker than a branch (0.9-1.5 m): the top of what stands below.
    EXPECT_EQ(field(votes, 1.5), Obstacle::kVegetation);
}

TEST(GridMapGrouping, PartsReadOverTheGroundAsNowKnown) {
    // A scan from afar put its surface 0.8 m too high under a canopy: the canopy's underside
    // at 2.2 m came out 1.4 m over that surface, below the robot, and INSURMOUNTABLE (one
    // cluster with the trunk).
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder far;
    far.Object(2.1, 2.1, 1.4, Obstacle::kInsurmountable, 0, 0.8)
        .Object(2.1, 2.1, 1.6, Obstacle::kInsurmountable, 0, 0.8);
    m.Insert(far.Frame());
    Index idx;
    ASSERT_TRUE(m.IndexOf(2.1, 2.1, &idx));
    const ObjectPart& canopy = m.At(idx).parts[static_cast<int>(Slot::kSolid)];
    EXPECT_FLOAT_EQ(m.Bottom(m.At(idx), canopy), 1.4F);  // the field's ground is not known yet
    EXPECT_EQ(SummaryAt(m, 2.1, 2.1).type, Obstacle::kInsurmountable);
    // Closer, the field's own ground is seen at 0: the canopy starts 2.2 m over it, above the
    // robot (2.0 m): overhead, harmless.
    FrameBuilder near;
    near.Ground(2.1, 2.1, 0.0).Ground(2.12, 2.1, 0.0);
    m.Insert(near.Frame());
    EXPECT_FLOAT_EQ(m.Bottom(m.At(idx), canopy), 2.2F);
    EXPECT_FLOAT_EQ(m.Top(m.At(idx), canopy), 2.4F);
    EXPECT_EQ(SummaryAt(m, 2.1, 2.1).type, Obstacle::kHarmlessOverhang);
    EXPECT_FALSE(IsCritical(SummaryAt(m, 2.1, 2.1).type));
    // A trunk seen over the right surface stays insurmountable.
    FrameBuilder trunk;
    trunk.Ground(3.1, 2.1, 0.5)
        .Object(3.1, 2.1, 0.2, Obstacle::kInsurmountable, 1, 0.5)
        .Object(3.1, 2.1, 2.5, Obstacle::kInsurmountable, 1, 0.5);
    m.Insert(trunk.Frame());
    EXPECT_EQ(SummaryAt(m, 3.1, 2.1).type, Obstacle::kInsurmountable);
    EXPECT_NEAR(SummaryAt(m, 3.1, 2.1).top, 2.5F, 1e-5);
}

TEST(GridMapGrouping, AFewCriticalReturnsDoNotMakeAPartCritical) {
    auto drive = [](double share) {
        Config c;
        c.map.critical_share = share;
        GridMap m{c};
        m.Recentre(0.5, 0.5);
        // Twenty scans of a bush at (2.1, 2.1) and of a trunk standing in grass at (3.1, 2.1):
        // one scan chains the bush to the canopy above it (INSURMOUNTABLE); the trunk's field
        // holds its returns and as many of the grass around it (TACTILE).
        for (int k = 0; k < 20; ++k) {
            FrameBuilder f;
            f.stamp = k;
            f.Ground(2.1, 2.1).Ground(3.1, 2.1);
            const Obstacle bush = k == 7 ? Obstacle::kInsurmountable : Obstacle::kTactile;
            f.Object(2.1, 2.1, 0.6, bush, 0).Object(2.12, 2.1, 0.9, bush, 0);
            f.Object(2.14, 2.1, 1.2, Obstacle::kTactile, 0);
            f.Object(3.1, 2.1, 0.5, Obstacle::kInsurmountable, 1)
                .Object(3.1, 2.1, 1.5, Obstacle::kInsurmountable, 1);
            f.Object(3.12, 2.1, 0.3, Obstacle::kTactile, 2)
                .Object(3.14, 2.1, 0.4, Obstacle::kTactile, 2);
            m.Insert(f.Frame());
        }
        return m;
    };
    const GridMap m = drive(Config().map.critical_share);
    EXPECT_EQ(PartAt(m, 2.1, 2.1, Slot::kSolid).type, Obstacle::kInsurmountable);  // as stored
    EXPECT_EQ(PartAt(m, 2.1, 2.1, Slot::kSolid).critical, 2);
    EXPECT_EQ(PartAt(m, 2.1, 2.1, Slot::kSolid).hits, 60);
    EXPECT_FALSE(IsCritical(SummaryAt(m, 2.1, 2.1).type));  // 2 of 60: a bush, to be tested
    EXPECT_EQ(SummaryAt(m, 2.1, 2.1).type, Obstacle::kTactile);
    EXPECT_EQ(SummaryAt(m, 3.1, 2.1).type, Obstacle::kInsurmountable);  // 40 of 80
    // critical_share 0: the union of all evidence, as the paper's map keeps it.
    EXPECT_EQ(SummaryAt(drive(0.0), 2.1, 2.1).type, Obstacle::kInsurmountable);
}

TEST(GridMapGrouping, GroundFloatingOverTheGroundAroundItIsACanopyNotGround) {
    // Level ground at 0 around (3.1, 2.1), seen first; then a scan from afar whose surface
    // climbed onto a canopy's underside: GROUND at 2.5 m (above the sensor at 1.4 m) and the
    // canopy's returns 0.1-0.5 m over it, INSURMOUNTABLE (one cluster with the trunk).
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder ground;
    for (double x = 2.5; x < 3.8; x += 0.2) {
        for (double y = 1.5; y < 2.8; y += 0.2) {
            if (std::abs(x - 3.1) > 0.05 || std::abs(y - 2.1) > 0.05) ground.Ground(x, y, 0.0);
        }
    }
    m.Insert(ground.Frame());
    FrameBuilder far;
    far.Ground(3.1, 2.1, 2.5).Ground(3.12, 2.1, 2.5);
    far.Object(3.1, 2.1, 0.1, Obstacle::kInsurmountable, 0, 2.5)
        .Object(3.1, 2.1, 0.5, Obstacle::kInsurmountable, 0, 2.5);
    // A bank rising to 2.3 m over (5.1, 2.1) and its neighbours: real ground above the sensor.
    for (double x = 4.5; x < 5.8; x += 0.2) far.Ground(x, 2.1, 2.3);
    m.Insert(far.Frame());
    Index idx;
    ASSERT_TRUE(m.IndexOf(3.1, 2.1, &idx));
    EXPECT_FALSE(std::isfinite(m.At(idx).ground.elevation));  // not taken as ground
    const ObjectPart& canopy = PartAt(m, 3.1, 2.1, Slot::kSolid);
    EXPECT_NEAR(m.Bottom(m.At(idx), canopy), 2.6F, 1e-4);  // read over the ground around it
    EXPECT_EQ(SummaryAt(m, 3.1, 2.1).type, Obstacle::kHarmlessOverhang);
    ASSERT_TRUE(m.IndexOf(5.1, 2.1, &idx));
    EXPECT_NEAR(m.At(idx).ground.elevation, 2.3F, 1e-5);  // the bank keeps its ground
}

TEST(GridMapGrouping, ContactStructureAboveTheRobotIsOverhead) {
    // A scan from afar whose surface lay wrong put a canopy's return 2 m over a surface 3.6 m
    // above the real ground: TACTILE, and VEGETATION beside it. A real rock, 0.5 m. Then the
    // real ground at 0 is seen.
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder far;
    far.Object(3.1, 2.1, 2.0, Obstacle::kTactile, 0, 3.6);     // world z 5.6
    far.Object(4.1, 2.1, 1.9, Obstacle::kVegetation, 1, 3.6);  // world z 5.5
    far.Object(6.1, 2.1, 0.5, Obstacle::kTactile, 3, 0.0);     // the rock
    m.Insert(far.Frame());
    // Before the ground is known the parts are read over their scan's surface.
    EXPECT_EQ(SummaryAt(m, 3.1, 2.1).type, Obstacle::kTactile);
    EXPECT_GE(SummaryAt(m, 3.1, 2.1).rating, 0.5F);
    FrameBuilder near;
    for (double x : {3.1, 4.1, 6.1}) near.Ground(x, 2.1, 0.0);
    m.Insert(near.Frame());
    EXPECT_EQ(SummaryAt(m, 3.1, 2.1).type, Obstacle::kHarmlessOverhang);
    EXPECT_FLOAT_EQ(SummaryAt(m, 3.1, 2.1).rating, 0.0F);
    EXPECT_EQ(SummaryAt(m, 4.1, 2.1).type, Obstacle::kHarmlessOverhang);
    EXPECT_EQ(SummaryAt(m, 6.1, 2.1).type, Obstacle::kTactile);  // the rock stays to be tested
    EXPECT_GE(SummaryAt(m, 6.1, 2.1).rating, 0.5F);
    // What the bumper found stays critical, however high its parts read.
    m.MarkCritical(3.1, 2.1, 0.05);
    EXPECT_TRUE(IsCritical(SummaryAt(m, 3.1, 2.1).type));
}

TEST(GridMapGrouping, OneCriticalReturnIsNoWall) {
    // A grass field that one scan's single return called a rise (STEP) and another field
    // whose single return a scan chained to a canopy (INSURMOUNTABLE), each with the grass
    // around it as structure to test: with map.critical_votes 2 both read as TACTILE; a second
    // critical return, from another scan, makes them critical; with 1 the first one did. A
    // hole's rim needs no second return: a ditch seen once may show no more of itself.
    auto drive = [](int votes, int scans) {
        Config c;
        c.map.critical_votes = votes;
        GridMap m{c};
        m.Recentre(0.5, 0.5);
        for (int k = 0; k < scans; ++k) {
            FrameBuilder f;
            f.stamp = k;
            f.Ground(2.1, 2.1).Ground(3.1, 2.1);
            f.Object(2.1, 2.1, 0.4, Obstacle::kStep, 0)
                .Object(2.12, 2.1, 0.3, Obstacle::kTactile, 0);
            f.Object(3.1, 2.1, 0.6, Obstacle::kInsurmountable, 1)
                .Object(3.12, 2.1, 0.5, Obstacle::kTactile, 1);
            f.Ground(4.1, 2.1).Add(4.1, 2.1, 0.0, PointClass::kGround, Obstacle::kNegative, 2, 0.0);
            m.Insert(f.Frame());
        }
        return m;
    };
    const GridMap once = drive(Config().map.critical_votes, 1);
    EXPECT_EQ(Config().map.critical_votes, 2);
    EXPECT_EQ(PartAt(once, 2.1, 2.1, Slot::kSolid).type, Obstacle::kStep);  // as stored
    EXPECT_EQ(PartAt(once, 2.1, 2.1, Slot::kSolid).critical, 1);
    EXPECT_EQ(SummaryAt(once, 2.1, 2.1).type, Obstacle::kTactile);
    EXPECT_EQ(SummaryAt(once, 3.1, 2.1).type, Obstacle::kTactile);
    EXPECT_LT(SummaryAt(once, 3.1, 2.1).rating, 1.0F);
    EXPECT_EQ(SummaryAt(once, 4.1, 2.1).type, Obstacle::kNegative);
    const GridMap twice = drive(Config().map.critical_votes, 2);
    EXPECT_EQ(SummaryAt(twice, 2.1, 2.1).type, Obstacle::kStep);
    EXPECT_EQ(SummaryAt(twice, 3.1, 2.1).type, Obstacle::kInsurmountable);
    const GridMap any = drive(1, 1);
    EXPECT_EQ(SummaryAt(any, 2.1, 2.1).type, Obstacle::kStep);
    EXPECT_EQ(SummaryAt(any, 3.1, 2.1).type, Obstacle::kInsurmountable);
    // What the bumper marked needs no votes.
    GridMap marked = drive(Config().map.critical_votes, 1);
    ASSERT_GT(marked.MarkCritical(3.1, 2.1, 0.05), 0);
    EXPECT_EQ(SummaryAt(marked, 3.1, 2.1).type, Obstacle::kInsurmountable);
}

TEST(GridMapGrouping, WhatTheBumperFoundStaysCriticalWhateverTheScansSay) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    ASSERT_GT(m.MarkCritical(2.1, 2.1, 0.1), 0);
    for (int k = 0; k < 10; ++k) {  // the grass over the hidden rock, seen again and again
        FrameBuilder f;
        f.stamp = k;
        f.Ground(2.1, 2.1).Object(2.1, 2.1, 0.4, Obstacle::kTactile, 0);
        f.Object(2.12, 2.1, 0.5, Obstacle::kTactile, 0);
        m.Insert(f.Frame());
    }
    EXPECT_GE(PartAt(m, 2.1, 2.1, Slot::kSolid).hits, 20);
    EXPECT_EQ(SummaryAt(m, 2.1, 2.1).type, Obstacle::kInsurmountable);
}

Config EveryBeam() {
    Config c;
    c.map.trace_every = 1;
    return c;
}

TEST(GridMapVoxels, ABeamThroughAKnownColumnCountsPassesAndItsHit) {
    GridMap m{EveryBeam()};
    m.Recentre(0.5, 0.1);
    FrameBuilder ground;
    for (double x = 0.1; x < 4.0; x += 0.2) ground.Ground(x, 0.1, 0.0);
    // One return high up in each element along the way, so the trace enters them.
    for (double x = 0.5; x < 4.0; x += 1.0) ground.Object(x, 0.1, 1.5, Obstacle::kTactile, 0);
    m.Insert(ground.Frame());  // (its own beams, from the default sensor, pass too)
    auto passes_now = [&m](double x, int k) {
        Index idx;
        m.IndexOf(x, 0.1, &idx);
        return static_cast<int>(m.VoxelPasses(idx, k));
    };
    std::vector<int> before;
    for (int col = 0; col < 16; ++col) {
        for (int k = 0; k < m.Voxels(); ++k) before.push_back(passes_now(0.1 + 0.2 * col, k));
    }
    Index end;
    ASSERT_TRUE(m.IndexOf(3.05, 0.1, &end));
    const int hits_before = m.VoxelHits(end, 2);
    FrameBuilder beam;  // a level beam 0.5 m up, from x = 0.05 to a return at x = 3.05
    beam.sensor = {0.05, 0.1, 0.5};
    beam.Object(3.05, 0.1, 0.5, Obstacle::kTactile, 3);
    m.Insert(beam.Frame());
    for (int col = 0; col < 16; ++col) {  // fields x in [0, 3.0): one pass each, in voxel 2
        for (int k = 0; k < m.Voxels(); ++k) {
            const int added = passes_now(0.1 + 0.2 * col, k) - before[col * m.Voxels() + k];
            const int expected = col < 15 && k == 2 ? 1 : 0;  // the return's own field: a hit
            EXPECT_EQ(added, expected) << "x " << 0.1 + 0.2 * col << " voxel " << k;
        }
    }
    EXPECT_EQ(m.VoxelHits(end, 2), hits_before + 1);
}

TEST(GridMapVoxels, BeamsPassingASolidTurnItIntoVegetationAndViceVersa) {
    GridMap m{EveryBeam()};
    m.Recentre(0.5, 0.5);
    FrameBuilder seen;
    seen.Ground(3.1, 0.1).Ground(2.9, 0.1).Ground(6.1, 0.1).Object(
        3.1, 0.1, 0.5, Obstacle::kTactile, 0);  // the scans called it TACTILE
    m.Insert(seen.Frame());
    EXPECT_EQ(SummaryAt(m, 3.1, 0.1).type, Obstacle::kTactile);
    for (int k = 0; k < 60; ++k) {  // then 60 beams pass through it to the ground behind
        FrameBuilder pass;
        pass.sensor = {0.1, 0.1, 0.6};
        pass.Ground(6.1, 0.1, 0.45);
        m.Insert(pass.Frame());
    }
    const FieldSummary s = SummaryAt(m, 3.1, 0.1);
    EXPECT_GT(s.permeability, 0.5F);
    EXPECT_EQ(s.type, Obstacle::kVegetation);
    EXPECT_LT(s.rating, 0.5F);
}

TEST(GridMapLayers, UnknownIsNanAndOccupancyFollowsRos) {
    GridMap m{Config()};
    m.Recentre(0.5, 0.5);
    FrameBuilder f;
    f.Ground(1.1, 1.1)
        .Object(2.1, 1.1, 1.0, Obstacle::kInsurmountable, 0)
        .Object(2.1, 1.1, 1.5, Obstacle::kInsurmountable, 0);
    m.Insert(f.Frame());
    const auto rating = LayerOf(m, "rating");
    const auto known = LayerOf(m, "known");
    std::vector<std::int8_t> occ(rating.size());
    Occupancy(m, occ.data());
    int unknown = 0;
    for (std::size_t k = 0; k < rating.size(); ++k) {
        if (known[k] == 0.0F) {
            EXPECT_TRUE(std::isnan(rating[k]));
            EXPECT_EQ(occ[k], -1);
            ++unknown;
        }
    }
    EXPECT_EQ(unknown, 200 * 200 - 2);
    Index tree;
    ASSERT_TRUE(m.IndexOf(2.1, 1.1, &tree));
    EXPECT_EQ(occ[static_cast<std::size_t>(tree.row) * 200 + tree.col], 100);
    Index free;
    ASSERT_TRUE(m.IndexOf(1.1, 1.1, &free));
    EXPECT_EQ(occ[static_cast<std::size_t>(free.row) * 200 + free.col], 0);
    EXPECT_THROW(Layer(m, "colour", nullptr), std::invalid_argument);
}

TEST(GridMap, MarkCriticalMakesADiscOfFieldsInsurmountable) {
    GridMap m{Config()};
    m.Recentre(0.0, 0.0);
    const int marked = m.MarkCritical(3.0, 1.0, 0.3);
    EXPECT_GE(marked, 4);  // fields of 0.2 m whose centres lie within 0.3 m
    EXPECT_LE(marked, 9);
    const FieldSummary hit = SummaryAt(m, 3.0, 1.0);
    EXPECT_TRUE(hit.known);
    EXPECT_EQ(hit.type, Obstacle::kInsurmountable);
    EXPECT_FLOAT_EQ(hit.rating, 1.0F);
    EXPECT_FALSE(SummaryAt(m, 3.6, 1.0).known);     // outside the disc: untouched
    EXPECT_EQ(m.MarkCritical(500.0, 0.0, 0.3), 0);  // outside the map
    EXPECT_EQ(m.MarkCritical(3.0, 1.0, -1.0), 0);
}

}  // namespace
}  // namespace undergrowth::memory
