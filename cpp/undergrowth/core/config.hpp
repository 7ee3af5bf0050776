// Every parameter of undergrowth, with the RAVON defaults (paper Sec. III-V, DESIGN.md).
//
// This header is the single source of truth. Each section is a plain struct with in-class
// defaults; its static `Fields` function lists every member once, with its key, unit, bounds and
// meaning. The Python `undergrowth.Config`, YAML files, `undergrowth dump-config` and the
// validation below are all generated from that list, so no default is written twice.
// Angles are stored in degrees (people type them) and read in radians through getters.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace undergrowth {

/// Description of one configuration field: key, unit and the closed or open interval it must
/// lie in. Produced by the helper constructors below, consumed by validation and the bindings.
struct FieldInfo {
    const char* key = "";
    const char* unit = "";  ///< "m", "deg", "m/s", "" for counts and switches.
    const char* doc = "";
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;  ///< true: value must be > lo; false: value must be >= lo.
    bool hi_open = false;  ///< true: value must be < hi; false: value must be <= hi.
};

/// Any finite value.
inline FieldInfo Finite(const char* key, const char* unit, const char* doc) {
    return FieldInfo{key, unit, doc};
}
/// An on/off switch (bool field).
inline FieldInfo Switch(const char* key, const char* doc) { return FieldInfo{key, "", doc}; }
/// A value > 0.
inline FieldInfo Positive(const char* key, const char* unit, const char* doc) {
    FieldInfo f{key, unit, doc};
    f.lo = 0.0;
    f.lo_open = true;
    return f;
}
/// A value >= 0.
inline FieldInfo NonNegative(const char* key, const char* unit, const char* doc) {
    FieldInfo f{key, unit, doc};
    f.lo = 0.0;
    return f;
}
/// A value in [lo, hi], or (lo, hi) when open.
inline FieldInfo Between(const char* key, const char* unit, const char* doc, double lo, double hi,
                         bool open = false) {
    FieldInfo f{key, unit, doc, lo, hi, open, open};
    return f;
}

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// The robot: size, wheels and driving limits (paper Sec. III). Vehicle frame: origin on the
/// ground midway between the front wheels' contact points, x forward, y left, z up.
struct VehicleParams {
    double length = 2.4;              ///< [m] footprint length (RAVON: a city car).
    double width = 1.4;               ///< [m] footprint width.
    double height = 2.0;              ///< [m] height including sensors; above it is SKY.
    double front_x = 0.4;             ///< [m] x of the footprint's front edge (the bumper).
    double wheel_diameter = 0.8;      ///< [m] wheel diameter; half of it bounds negative gaps.
    double ground_clearance = 0.3;    ///< [m] underbody clearance; NEAR_GROUND ends here.
    double bumper_top = 0.6;          ///< [m] top edge of the spring-mounted front bumper.
    double max_step = 0.3;            ///< [m] highest vertical step the wheels climb.
    double climb_limit_deg = 45.0;    ///< [deg] steepest slope the robot ascends.
    double descent_limit_deg = 45.0;  ///< [deg] steepest slope the robot descends.
    double max_speed = 2.0;           ///< [m/s] top speed.
    double creep_speed = 0.05;        ///< [m/s] tactile creep speed.

    double ClimbLimit() const { return climb_limit_deg * kDegToRad; }      ///< [rad]
    double DescentLimit() const { return descent_limit_deg * kDegToRad; }  ///< [rad]
    double RearX() const { return front_x - length; }                      ///< [m]
    double HalfWidth() const { return 0.5 * width; }                       ///< [m]

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.length, Positive("length", "m", "footprint length (paper Sec. III: a city car)"));
        f(p.width, Positive("width", "m", "footprint width"));
        f(p.height,
          Positive("height", "m", "height including sensors; structures above it are SKY"));
        f(p.front_x,
          Finite("front_x", "m", "x of the footprint's front edge (bumper) in the vehicle frame"));
        f(p.wheel_diameter, Positive("wheel_diameter", "m",
                                     "wheel diameter; a gap longer than half of it is a hole"));
        f(p.ground_clearance, Positive("ground_clearance", "m",
                                       "underbody clearance; NEAR_GROUND ends at this height"));
        f(p.bumper_top, Positive("bumper_top", "m",
                                 "top edge of the front bumper: a structure reaching lower meets "
                                 "the bumper (tactile test), one entirely higher passes over it "
                                 "and overhangs (paper Sec. V-D; RAVON's is not given, assumed)"));
        f(p.max_step, Positive("max_step", "m", "highest vertical step the wheels can climb"));
        f(p.climb_limit_deg,
          Between("climb_limit_deg", "deg", "steepest slope the robot ascends", 0.0, 90.0, true));
        f(p.descent_limit_deg, Between("descent_limit_deg", "deg",
                                       "steepest slope the robot descends", 0.0, 90.0, true));
        f(p.max_speed, Positive("max_speed", "m/s", "top speed"));
        f(p.creep_speed, Positive("creep_speed", "m/s", "creep speed for tactile tests"));
    }
};

/// Where the scanner (or the pan unit of a panned scanner) sits on the vehicle: the rigid
/// transform vehicle_T_sensor as translation and roll-pitch-yaw (applied yaw, then pitch, then
/// roll, i.e. R = Rz(yaw) Ry(pitch) Rx(roll)). RAVON: LMS291 at the front, 1.4 m high.
struct MountParams {
    double x = 0.5;          ///< [m]
    double y = 0.0;          ///< [m]
    double z = 1.4;          ///< [m] height over the wheel contact plane.
    double roll_deg = 0.0;   ///< [deg]
    double pitch_deg = 0.0;  ///< [deg]
    double yaw_deg = 0.0;    ///< [deg]

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.x, Finite("x", "m", "sensor origin x in the vehicle frame"));
        f(p.y, Finite("y", "m", "sensor origin y in the vehicle frame"));
        f(p.z, Positive("z", "m", "sensor origin height over the wheel contact plane"));
        f(p.roll_deg, Between("roll_deg", "deg", "sensor roll about x", -180.0, 180.0));
        f(p.pitch_deg, Between("pitch_deg", "deg", "sensor pitch about y", -90.0, 90.0));
        f(p.yaw_deg, Between("yaw_deg", "deg", "sensor yaw about z", -180.0, 180.0));
    }
};

/// Analysis of one vertical section (paper Sec. V-A).
struct ScanParams {
    double max_range = 20.0;       ///< [m] horizontal distance cut-off (paper Sec. V: ~20 m).
    double min_range = 0.0;        ///< [m] returns closer to the sensor are discarded.
    double d_min = 0.2;            ///< [m] search distance of Eq. 1 (one 0.2 m map field).
    double lookahead = 1.0;        ///< [m] reach of the undercut test of representatives.
    double gap_climb_deg = 15.0;   ///< [deg] over the last slope, the rise across a gap.
    double floating_margin = 1.0;  ///< [m] a representative a beam passed this far below floats.
    double ground_band = 0.1;      ///< [m] |height over surface| up to which a point is GROUND.
    double sky_margin = 0.0;       ///< [m] extra margin over vehicle.height before SKY.
    double extrapolation = 1.0;    ///< [m] how far past the last representative points are judged.
    double azimuth_bin_deg = 0.5;  ///< [deg] column width when a cloud is binned by azimuth.
    bool ignore_footprint = true;  ///< points over the vehicle footprint are self hits: UNKNOWN.

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.max_range, Positive("max_range", "m",
                                "horizontal range cut-off; sample density is too low beyond "
                                "(paper Sec. V: about 20 m)"));
        f(p.min_range, NonNegative("min_range", "m", "returns closer to the sensor are dropped"));
        f(p.d_min,
          Positive("d_min", "m", "search distance of Eq. 1 for the next ground representative"));
        f(p.lookahead, NonNegative("lookahead", "m",
                                   "a representative is dropped when a return this far ahead "
                                   "lies lower than the climb limit allows (it was vegetation)"));
        f(p.gap_climb_deg,
          Between("gap_climb_deg", "deg",
                  "across a stretch with no return (a shadow) the surface rises at most "
                  "vehicle.max_step plus this much steeper than its last segment (a canopy "
                  "behind its trunk is not ground)",
                  0.0, 90.0));
        f(p.floating_margin,
          Positive("floating_margin", "m",
                   "a ground representative that the beam to a farther return passed more than "
                   "this far beneath floats over free space (a canopy's underside) and is "
                   "dropped; grass tops up to about this high are left to the other rules"));
        f(p.ground_band,
          Positive("ground_band", "m", "points within this height of the surface are GROUND"));
        f(p.sky_margin,
          NonNegative("sky_margin", "m", "margin over vehicle.height before a point is SKY"));
        f(p.extrapolation, NonNegative("extrapolation", "m",
                                       "points up to this far beyond the last ground "
                                       "representative are judged against the last segment; "
                                       "farther ones are UNKNOWN"));
        f(p.azimuth_bin_deg, Between("azimuth_bin_deg", "deg",
                                     "column width when an unorganised cloud is binned by "
                                     "azimuth around the sensor",
                                     0.0, 90.0, true));
        f(p.ignore_footprint,
          Switch("ignore_footprint", "points above the vehicle footprint are self hits (UNKNOWN)"));
    }
};

/// Vegetation discrimination by shadow and penetration (paper Sec. V-B, Fig. 4).
struct VegetationParams {
    double beam_spacing_deg = 0.0;   ///< [deg] elevation step between beams; 0: estimated.
    double shadow_tolerance = 1.0;   ///< [beam gaps] slack of the shadow tests.
    double flexible_share = 0.5;     ///< share of an object's points that must show penetration.
    double permeability_min = 0.15;  ///< share of beams across an object that must pass it.

    double BeamSpacing() const { return beam_spacing_deg * kDegToRad; }  ///< [rad]

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.beam_spacing_deg,
          Between("beam_spacing_deg", "deg",
                  "elevation step between neighbouring beams, the gap bare ground would show "
                  "(LMS291: 0.5); 0 estimates it per column from the returns",
                  0.0, 45.0));
        f(p.shadow_tolerance,
          NonNegative("shadow_tolerance", "beam gaps",
                      "ground seen this many bare-ground beam gaps inside the shadow a solid "
                      "would cast still counts as shadowed"));
        f(p.flexible_share, Between("flexible_share", "",
                                    "an object is vegetation when at least this share of its "
                                    "points shows beams penetrating to the ground",
                                    0.0, 1.0));
        f(p.permeability_min,
          Between("permeability_min", "",
                  "of the beams aimed within an object's elevation span, the share that passed it "
                  "to reach the ground beyond must be at least this for vegetation (objects "
                  "spanning 4 beams or more; cars and hedges stop nearly all)",
                  0.0, 1.0));
    }
};

/// Roughness, negative obstacles and steps (paper Sec. V-C, Fig. 5).
struct TerrainParams {
    double roughness_overlap = 0.5;  ///< overlap of consecutive one-vehicle-length windows.
    double ledge_length = 2.4;       ///< [m] elevated stretches longer than this are ledges.
    double step_face_deg = 60.0;     ///< [deg] a step's face is at least this steep.
    /// [deg] a gap in the ground returns whose edge a beam meets shallower than this is a hole
    /// only with its far side seen; 0: at any angle, the paper's rule. The angle is to the
    /// horizon, or to the approach's line where that falls away (on a slope down the beams meet
    /// the ground more grazing). 12 degrees is 6.6 m on the flat for RAVON's LMS291 at 1.4 m,
    /// 8 m for an HDL-64 at 1.73 m.
    double hole_depression_deg = 12.0;

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.roughness_overlap,
          Between("roughness_overlap", "",
                  "overlap of consecutive roughness windows, each one vehicle length long "
                  "(paper Sec. V-C: overlapping sections)",
                  0.0, 0.95));
        f(p.ledge_length,
          Positive("ledge_length", "m",
                   "a raised stretch of surface with a shadow behind it is an object on the "
                   "ground if shorter than this (RAVON's length), else a ledge: a STEP"));
        f(p.step_face_deg,
          Between("step_face_deg", "deg",
                  "the face of a step rises at least this steeply from its lowest to its highest "
                  "return; the front of dense grass slants more gently",
                  0.0, 90.0, true));
        f(p.hole_depression_deg,
          Between("hole_depression_deg", "deg",
                  "a gap in the ground returns whose edge the beam meets shallower than this "
                  "(below the horizon, or below the approach's line where that falls away) is "
                  "a hole only if its far side is seen too, back at the approach's level (0: at "
                  "any angle); at grazing angles the beams do not get through grass, the "
                  "surface rides on its tops, and the drop from a meadow's tops to the bare "
                  "ground beyond looks like a ditch's rim",
                  0.0, 90.0));
    }
};

/// Range-adaptive DBSCAN over the non-ground points of a column (paper Sec. V-D).
struct ClusterParams {
    double eps_min = 0.2;         ///< [m] clustering radius next to the sensor.
    double eps_per_metre = 0.02;  ///< [m/m] growth of the radius with range (polar sampling).
    double eps_beams = 2.5;       ///< [beam gaps] the radius spans at least this many beam gaps.
    int min_points = 2;           ///< DBSCAN minPts: a lone return is noise (dust, rain).
    double trunk_reach = 0.3;     ///< [m] a tree's low returns this near its trunk are trunk.
    /// [m] flexible, nothing above it, and topping out less than this over SkyMin: a bush, not
    /// a tree. 0.3 m admits crowns to 2.3 m on RAVON (the dense bushes of the simulator reach
    /// 2.05 m); taller flexible structure keeps the paper's tree rule.
    double bush_above = 0.3;

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.eps_min, Positive("eps_min", "m", "DBSCAN radius next to the sensor"));
        f(p.eps_per_metre, NonNegative("eps_per_metre", "m/m",
                                       "growth of the radius with range: laser samples spread "
                                       "with distance (paper Sec. V-D)"));
        f(p.eps_beams, NonNegative("eps_beams", "beam gaps",
                                   "the radius spans at least this many beam gaps at the "
                                   "point's range, so sparse multi-beam columns still connect"));
        f(p.min_points,
          Between("min_points", "", "DBSCAN minPts; smaller groups are noise (dust, rain)", 1.0,
                  1000.0));
        f(p.trunk_reach,
          NonNegative("trunk_reach", "m",
                      "a tree cluster's returns below half the vehicle's height farther than this "
                      "along the column from its trunk (its returns above) are ground cover "
                      "chained to the trunk's base, judged as such, not INSURMOUNTABLE"));
        f(p.bush_above,
          NonNegative("bush_above", "m",
                      "a cluster touching ground and SKY is a tree (INSURMOUNTABLE) unless the "
                      "scan's penetration evidence says it is flexible, its highest return lies "
                      "less than this above the SKY class's lower bound and no other structure "
                      "lies above it: a bush just taller than the robot, judged as "
                      "VEGETATION or TACTILE (0 makes every such cluster a tree)"));
    }
};

/// Severity rating of points (paper Sec. VIII-A: < 0.5 drive slowly, >= 0.5 tactile only).
struct RatingParams {
    double roughness_ref = 0.1;  ///< [m] roughness (std) at which ground reaches 0.49.

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.roughness_ref, Positive("roughness_ref", "m",
                                    "standard deviation of the ground about its regression "
                                    "line at which ground is rated 0.49 (slowest driving)"));
    }
};

/// The short-term memory (paper Sec. VI): a scrolling robot-centred grid map.
struct MapParams {
    double size = 40.0;             ///< [m] side of the square map, a whole number of elements.
    double field_size = 0.2;        ///< [m] side of one field (one wheel's contact area).
    int element_fields = 5;         ///< fields per element side: 1 m elements of 5 x 5 fields.
    double centre_margin = 0.1;     ///< [m] the centre area is one element plus this each side.
    double ground_update = 0.3;     ///< weight of the newest scan in a field's ground estimate.
    double voxel_size = 0.2;        ///< [m] height of one voxel of a field's column.
    double trace_length = 4.0;      ///< [m] the last stretch of each beam traced through voxels.
    int trace_every = 4;            ///< every k-th beam (and its return) enters the voxels.
    double scan_weight = 20.0;      ///< [beams] weight of the scan's verdict against voxels.
    double permeable_share = 0.3;   ///< voxel pass share at which a structure is fully flexible.
    double critical_share = 0.1;    ///< share of critical returns a ground-contact part needs.
    int critical_votes = 2;         ///< critical returns a ground-contact part needs, at least.
    int branch_votes = 5;           ///< critical returns that make a thin overhang a branch.
    double branch_share = 0.8;      ///< share of its returns critical, for such a branch.
    double branch_thickness = 0.2;  ///< [m] at most this from its bottom to its top.

    int FieldsPerSide() const { return static_cast<int>(std::lround(size / field_size)); }
    double ElementSize() const { return field_size * element_fields; }  ///< [m]

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.size, Positive("size", "m",
                           "side of the square, robot-centred map; a whole number of elements "
                           "(default 40 m x 40 m)"));
        f(p.field_size, Positive("field_size", "m",
                                 "side of one field: the contact area of one wheel (paper Sec. VI: "
                                 "20 cm)"));
        f(p.element_fields,
          Between("element_fields", "",
                  "fields per element side; elements scroll and bound object merging (paper: 5, "
                  "1 m elements)",
                  1.0, 100.0));
        f(p.centre_margin, NonNegative("centre_margin", "m",
                                       "the centre area, where the robot may move without the map "
                                       "scrolling, is one element plus this margin on each side, "
                                       "so the map does not oscillate"));
        f(p.ground_update, Between("ground_update", "",
                                   "weight of the newest scan in a field's elevation, slope and "
                                   "roughness (exponential update; the first scan sets them)",
                                   0.0, 1.0, true));
        f(p.voxel_size, Positive("voxel_size", "m",
                                 "height of one voxel of a field's column, from the ground to the "
                                 "robot's height"));
        f(p.trace_length, NonNegative("trace_length", "m",
                                      "how much of each beam, back from its return, is traced "
                                      "through the voxels to count passes"));
        f(p.trace_every, Between("trace_every", "",
                                 "only every k-th beam and its return enter the voxel "
                                 "statistics (k = 1: all); the ratio of passes to hits is what "
                                 "counts, and a frame holds far more beams than it needs",
                                 1.0, 1000.0));
        f(p.scan_weight, NonNegative("scan_weight", "beams",
                                     "weight of the scans' verdict in an object's vegetation "
                                     "estimate, in beams: the voxel statistics outweigh it once "
                                     "more beams than this met the object's voxels"));
        f(p.permeable_share, Between("permeable_share", "",
                                     "share of beams passing an object's voxels at which it counts "
                                     "as fully flexible (grass lets about a third through)",
                                     0.0, 1.0, true));
        f(p.critical_share,
          Between(
              "critical_share", "",
              "share of an INSURMOUNTABLE ground-contact part's returns, over all scans, that the "
              "scans judged critical, below which the part reads as a structure to test "
              "(TACTILE or VEGETATION): a bush that one scan in twenty chains to the canopy "
              "above it is a bush; a trunk's field is mostly trunk returns. 0: any critical "
              "return makes the part critical (the union of all evidence)",
              0.0, 1.0));
        f(p.critical_votes,
          Between("critical_votes", "returns",
                  "returns judged critical by their scans, summed over all scans, that an "
                  "INSURMOUNTABLE or STEP ground-contact part needs to read as critical; with "
                  "fewer it reads as a structure to test (TACTILE or VEGETATION). One return in "
                  "grass that a scan calls a rise or chains to a canopy is no wall: on the "
                  "simulator's courses 2 took the false STEP field-seconds near the trail from "
                  "863 to 359 and found as many truth-critical cells. 1: any critical return "
                  "counts (what the bumper marked stays critical either way; holes need none)",
                  1.0, 65535.0));
        f(p.branch_votes,
          Between("branch_votes", "returns",
                  "an overhang part over vegetation or a structure to test reads as resting on "
                  "it (a bush's top seen apart from the bush) unless it is a branch: at least "
                  "this many returns judged critical by their scans, at least branch_share of "
                  "all its returns, and at most branch_thickness thick. Scans that see a low "
                  "branch over tall grass join some of its returns to the grass, lifting the "
                  "grass's top to the branch",
                  1.0, 65535.0));
        f(p.branch_share, Between("branch_share", "",
                                  "share of a branch's returns that its scans judged critical "
                                  "(see branch_votes)",
                                  0.0, 1.0));
        f(p.branch_thickness, NonNegative("branch_thickness", "m",
                                          "a branch's part is at most this from its lowest to "
                                          "its highest return (see branch_votes)"));
    }
};

/// The virtual sensors' default regions (paper Sec. VII), in the vehicle frame.
struct SensorParams {
    double polar_fov_deg = 180.0;    ///< [deg] front polar map: field of view.
    double polar_sector_deg = 10.0;  ///< [deg] front polar map: sector width.
    double polar_range = 10.0;       ///< [m] front polar map: reach from the bumper.
    int lanes = 7;                   ///< front Cartesian map: lanes across.
    double lane_width = 0.6;         ///< [m] width of one lane.
    double lane_length = 10.0;       ///< [m] reach of the lanes from the bumper.
    double side_width = 3.0;         ///< [m] side maps: reach sideways from the footprint.
    int side_cells = 6;              ///< side maps: cells along the vehicle (and its length ahead).
    double rear_length = 5.0;        ///< [m] rear map: reach behind the footprint.
    int rear_lanes = 4;              ///< rear map: lanes across.

    template <class Self, class F>
    static void Fields(Self& p, F&& f) {
        f(p.polar_fov_deg,
          Between("polar_fov_deg", "deg", "field of view of the front polar sector map", 0.0, 360.0,
                  true));
        f(p.polar_sector_deg, Between("polar_sector_deg", "deg",
                                      "sector width of the front polar map", 0.0, 180.0, true));
        f(p.polar_range, Positive("polar_range", "m", "reach of the front polar map"));
        f(p.lanes, Between("lanes", "", "lanes of the front Cartesian map", 1.0, 64.0));
        f(p.lane_width, Positive("lane_width", "m", "width of one front lane"));
        f(p.lane_length, Positive("lane_length", "m", "reach of the front lanes from the bumper"));
        f(p.side_width, Positive("side_width", "m", "reach of the side maps from the footprint"));
        f(p.side_cells,
          Between("side_cells", "", "cells of each side map along the vehicle", 1.0, 64.0));
        f(p.rear_length,
          Positive("rear_length", "m", "reach of the rear map behind the footprint"));
        f(p.rear_lanes, Between("rear_lanes", "", "lanes of the rear map", 1.0, 64.0));
    }
};

/// The whole configuration. Sections are visited in a fixed order by `Sections`.
struct Config {
    VehicleParams vehicle;
    MountParams mount;
    ScanParams scan;
    VegetationParams vegetation;
    TerrainParams terrain;
    ClusterParams cluster;
    RatingParams rating;
    MapParams map;
    SensorParams sensors;

    template <class Self, class F>
    static void Sections(Self& c, F&& f) {
        f("vehicle", c.vehicle);
        f("mount", c.mount);
        f("scan", c.scan);
        f("vegetation", c.vegetation);
        f("terrain", c.terrain);
        f("cluster", c.cluster);
        f("rating", c.rating);
        f("map", c.map);
        f("sensors", c.sensors);
    }

    /// [m] upper limit of NEAR_GROUND: the ground clearance.
    double NearGroundMax() const { return vehicle.ground_clearance; }
    /// [m] lower limit of SKY: vehicle height plus margin.
    double SkyMin() const { return vehicle.height + scan.sky_margin; }
};

/// Checks every field against its bounds and the relations between fields. Returns one message
/// per problem, each starting with the dotted key ("vehicle.height: must be > 0, got -1").
/// An empty vector means the configuration is valid.
std::vector<std::string> Validate(const Config& config);

}  // namespace undergrowth
