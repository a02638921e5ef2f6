// The shipped catalogue loads and is physically sane; overrides work; bad files and bad names
// give errors that point at the file, line and key.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fingerbench/io/config.hpp"
#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/objects/hollow.hpp"
#include "fingerbench/objects/mass_properties.hpp"

namespace fo = fingerbench::objects;
namespace fs = std::filesystem;
using fingerbench::io::ConfigError;

namespace {

constexpr double kPi = std::numbers::pi;

double ball_mass(double r, double rho) { return rho * 4.0 / 3.0 * kPi * r * r * r; }

// A scratch directory removed at the end of each test.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("fb-objects-test-" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The message of the ConfigError thrown by `f`, or "" if none was thrown.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kValidBox =
    "name: crate\n"                          // 1
    "description: test box\n"                // 2
    "shape: box\n"                           // 3
    "size: {x: 0.08, y: 0.08, z: 0.1}\n"     // 4
    "hollow: {wall_thickness: 0.008}\n"      // 5
    "density: 600\n"                         // 6
    "friction: 0.6\n"                        // 7
    "inner_masses:\n"                        // 8
    "  - radius: 0.015\n"                    // 9
    "    mass: 0.16\n"                       // 10
    "    start_position: [0, 0, -0.027]\n";  // 11

}  // namespace

TEST(Catalogue, ShipsThePaperObjectsAndAtLeastThreeMore) {
  const std::vector<std::string> names = fo::object_names();
  for (const char* required : {"tin", "plastic-ball", "box-lead-ball"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  EXPECT_GE(names.size(), 6u);
}

TEST(Catalogue, EveryObjectLoadsAndIsPhysicallySane) {
  for (const std::string& name : fo::object_names()) {
    SCOPED_TRACE(name);
    const fo::ObjectSpec spec = fo::load_object(name);
    EXPECT_EQ(spec.name, name);
    EXPECT_FALSE(spec.description.empty());
    EXPECT_FALSE(spec.shapes.empty());
    EXPECT_FALSE(spec.outer_shapes.empty());
    EXPECT_GT(spec.mass_kg, 0.0);
    EXPECT_LT(spec.total_mass_kg(), 2.0);  // everyday objects the hand can lift
    EXPECT_TRUE(fo::satisfies_triangle_inequality(spec.inertia_diag_kgm2))
        << spec.inertia_diag_kgm2.transpose();
    EXPECT_NEAR(spec.inertia_axes.determinant(), 1.0, 1e-9);
    EXPECT_GE(spec.friction, 0.0);
    EXPECT_GE(spec.restitution, 0.0);
    EXPECT_LE(spec.restitution, 1.0);
    // Hand-sized: every primitive fits in a 25 cm cube around the origin.
    for (const fo::Primitive& p : spec.outer_shapes) {
      EXPECT_LT(p.pose.translation().norm() + p.size.maxCoeff(), 0.25);
    }
    double inner_total = 0.0;
    for (const fo::InnerMass& m : spec.inner_masses) {
      ASSERT_TRUE(spec.hollow);
      EXPECT_GE(fo::clearance_m(spec.cavity, m.start_position_m, m.radius_m), -1e-9);
      EXPECT_GT(m.mass_kg, 0.0);
      inner_total += m.mass_kg;
    }
    EXPECT_NEAR(spec.total_mass_kg(), spec.mass_kg + inner_total, 1e-12);
  }
}

TEST(Catalogue, PaperObjectsHaveRealisticValues) {
  const fo::ObjectSpec tin = fo::load_object("tin");
  ASSERT_EQ(tin.shapes.size(), 1u);
  EXPECT_EQ(tin.shapes[0].kind, fo::ShapeKind::Cylinder);
  EXPECT_GE(tin.shapes[0].size.x(), 0.037);
  EXPECT_LE(tin.shapes[0].size.x(), 0.042);
  EXPECT_GE(tin.shapes[0].size.z(), 0.110);
  EXPECT_LE(tin.shapes[0].size.z(), 0.160);
  EXPECT_GE(tin.mass_kg, 0.35);
  EXPECT_LE(tin.mass_kg, 0.45);
  // Solid cylinder, textbook.
  const double r = tin.shapes[0].size.x(), h = tin.shapes[0].size.z();
  EXPECT_NEAR(tin.inertia_diag_kgm2.z(), 0.5 * tin.mass_kg * r * r, 1e-12);
  EXPECT_NEAR(tin.inertia_diag_kgm2.x(), tin.mass_kg * (3 * r * r + h * h) / 12, 1e-12);

  const fo::ObjectSpec ball = fo::load_object("plastic-ball");
  EXPECT_EQ(ball.shapes[0].kind, fo::ShapeKind::Sphere);
  EXPECT_GE(ball.shapes[0].size.x(), 0.040);
  EXPECT_LE(ball.shapes[0].size.x(), 0.045);
  EXPECT_GE(ball.mass_kg, 0.1);
  EXPECT_LE(ball.mass_kg, 0.3);

  const fo::ObjectSpec box = fo::load_object("box-lead-ball");
  EXPECT_TRUE(box.hollow);
  EXPECT_EQ(box.shapes.size(), 6u);  // plates
  ASSERT_EQ(box.inner_masses.size(), 1u);
  const fo::InnerMass& lead = box.inner_masses[0];
  EXPECT_NEAR(lead.mass_kg, ball_mass(lead.radius_m, 11340), 1e-12);
  const Eigen::Vector3d outer = box.outer_shapes[0].size;
  const Eigen::Vector3d inner = outer.array() - 2 * box.wall_thickness_m;
  EXPECT_NEAR(box.mass_kg, 600 * (outer.prod() - inner.prod()), 1e-12);
  EXPECT_GE(box.mass_kg, 0.10);  // a small plywood craft box: 0.1-0.25 kg
  EXPECT_LE(box.mass_kg, 0.25);
  EXPECT_GE(box.wall_thickness_m, 0.008);  // thick enough for 240 Hz (bullet-fcl-notes)
}

TEST(Catalogue, CompoundComLeansTowardsTheExtraPart) {
  const fo::ObjectSpec mug = fo::load_object("mug");
  EXPECT_GT(mug.com_m.x(), 0.0);  // the handle is at +x
  EXPECT_NEAR(mug.com_m.y(), 0.0, 1e-12);
  EXPECT_NEAR(mug.com_m.z(), 0.0, 1e-12);  // handle symmetric in z
  const fo::ObjectSpec bottle = fo::load_object("bottle");
  EXPECT_GT(bottle.com_m.z(), 0.0);  // the neck is above the body's centre
  EXPECT_NEAR(bottle.com_m.head<2>().norm(), 0.0, 1e-12);
}

TEST(Catalogue, OverridesChangeValues) {
  const fo::ObjectSpec base = fo::load_object("tin");
  const std::vector<std::string> sets = {"mass=0.35", "object.friction=0.4", "size.radius=0.04"};
  const fo::ObjectSpec changed = fo::load_object("tin", sets);
  EXPECT_DOUBLE_EQ(changed.mass_kg, 0.35);
  EXPECT_DOUBLE_EQ(changed.friction, 0.4);
  EXPECT_DOUBLE_EQ(changed.shapes[0].size.x(), 0.04);
  EXPECT_NE(changed.inertia_diag_kgm2.z(), base.inertia_diag_kgm2.z());
  EXPECT_NEAR(changed.inertia_diag_kgm2.z(), 0.5 * 0.35 * 0.04 * 0.04, 1e-12);
}

TEST(Catalogue, MassOverrideReplacesAFileDensity) {
  const std::vector<std::string> sets = {"inner_masses.0.mass=0.2", "mass=0.3"};
  const fo::ObjectSpec box = fo::load_object("box-lead-ball", sets);  // the file gives densities
  EXPECT_DOUBLE_EQ(box.inner_masses[0].mass_kg, 0.2);
  EXPECT_DOUBLE_EQ(box.mass_kg, 0.3);
  const std::vector<std::string> by_density = {"object.density=800"};
  const fo::ObjectSpec tin = fo::load_object("tin", by_density);  // the file gives a mass
  const double r = tin.shapes[0].size.x(), h = tin.shapes[0].size.z();
  EXPECT_NEAR(tin.mass_kg, 800 * kPi * r * r * h, 1e-12);
}

TEST(Catalogue, UnknownObjectListsTheKnownOnes) {
  const std::string message = error_of([] { fo::load_object("teapot"); });
  EXPECT_NE(message.find("teapot"), std::string::npos) << message;
  for (const std::string& name : fo::object_names()) {
    EXPECT_NE(message.find(name), std::string::npos) << name << " missing in: " << message;
  }
}

TEST(Catalogue, DataDirFromTheEnvironment) {
  const TempDir dir;
  fs::create_directories(dir.path() / "objects");
  dir.write("objects/crate.yaml", kValidBox);
  dir.write("objects/wrong-name.yaml", kValidBox);
  setenv("FINGERBENCH_DATA_DIR", dir.path().c_str(), 1);
  const std::vector<std::string> names = fo::object_names();
  const fo::ObjectSpec crate = fo::load_object("crate");
  const std::string mismatch = error_of([] { fo::load_object("wrong-name"); });
  unsetenv("FINGERBENCH_DATA_DIR");
  EXPECT_EQ(names, (std::vector<std::string>{"crate", "wrong-name"}));
  EXPECT_EQ(crate.inner_masses.size(), 1u);
  EXPECT_NE(mismatch.find("key 'name'"), std::string::npos) << mismatch;
}

TEST(Catalogue, ValidTestFileLoads) {
  const TempDir dir;
  const fo::ObjectSpec crate = fo::load_object_file(dir.write("crate.yaml", kValidBox));
  EXPECT_EQ(crate.name, "crate");
  EXPECT_DOUBLE_EQ(crate.inner_masses[0].mass_kg, 0.16);
  EXPECT_EQ(crate.source_file, (dir.path() / "crate.yaml").string());
}

// Each bad variant of kValidBox: the replaced line, and what the message must contain.
struct BadCase {
  const char* what;
  std::string from;
  std::string to;
  std::string expect_at;   // ":LINE:" of the offending key
  std::string expect_key;  // the key named in the message
};

TEST(Catalogue, BadFilesNameFileLineAndKey) {
  const std::vector<BadCase> cases = {
      {"unknown key", "friction: 0.6\n", "friction: 0.6\nfrction: 0.6\n", ":8:", "frction"},
      {"wrong type", "density: 600", "density: heavy", ":6:", "density"},
      {"non-positive size", "y: 0.08", "y: 0", ":4:", "size.y"},
      {"negative friction", "friction: 0.6", "friction: -0.1", ":7:", "friction"},
      {"unknown shape", "shape: box", "shape: teapot", ":3:", "shape"},
      {"mass and density", "density: 600", "density: 600\nmass: 0.2", ":6:", "density"},
      {"ball outside the cavity", "[0, 0, -0.027]", "[0.02, 0, -0.027]", ":11:", "start_position"},
      {"ball too big", "radius: 0.015", "radius: 0.035", ":9:", "radius"},
      {"wall leaves no cavity", "wall_thickness: 0.008", "wall_thickness: 0.04",
       ":5:", "wall_thickness"},
      {"negative inner mass", "mass: 0.16", "mass: -0.16", ":10:", "mass"},
      {"inner mass without hollow", "hollow: {wall_thickness: 0.008}\n", "", ":8:", "inner_masses"},
      {"hollow sphere", "shape: box\nsize: {x: 0.08, y: 0.08, z: 0.1}",
       "shape: sphere\nsize: {radius: 0.05}", ":5:", "hollow"},
      {"box size on a cylinder", "shape: box\nsize: {x: 0.08, y: 0.08, z: 0.1}",
       "shape: cylinder\nsize: {radius: 0.05, height: 0.1, x: 1}", ":4:", "x"},
      {"restitution above 1", "friction: 0.6", "friction: 0.6\nrestitution: 1.5",
       ":8:", "restitution"},
  };
  const TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    std::string text = kValidBox;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, c.from.size(), c.to);
    const fs::path file = dir.write("bad.yaml", text);
    const std::string message = error_of([&] { fo::load_object_file(file); });
    EXPECT_NE(message.find(file.string() + c.expect_at), std::string::npos) << message;
    EXPECT_NE(message.find(c.expect_key), std::string::npos) << message;
  }
}

TEST(Catalogue, BadOverrideNamesTheSet) {
  const std::vector<std::string> not_a_number = {"object.mass=abc"};
  const std::string m1 = error_of([&] { fo::load_object("tin", not_a_number); });
  EXPECT_NE(m1.find("--set object.mass=abc"), std::string::npos) << m1;
  const std::vector<std::string> unknown = {"mas=0.3"};
  const std::string m2 = error_of([&] { fo::load_object("tin", unknown); });
  EXPECT_NE(m2.find("mas"), std::string::npos) << m2;
  const std::vector<std::string> negative = {"friction=-1"};
  const std::string m3 = error_of([&] { fo::load_object("tin", negative); });
  EXPECT_NE(m3.find("friction"), std::string::npos) << m3;
}

TEST(Catalogue, GivenInertiaIsChecked) {
  const TempDir dir;
  const std::string ball =
      "name: b\ndescription: d\nshape: sphere\nsize: {radius: 0.04}\nmass: 0.1\n"
      "friction: 0.5\ninertia: [1e-4, 1e-4, 3e-4]\n";
  const std::string message = error_of([&] { fo::load_object_file(dir.write("b.yaml", ball)); });
  EXPECT_NE(message.find(":7:"), std::string::npos) << message;
  EXPECT_NE(message.find("inertia"), std::string::npos) << message;
}

TEST(Catalogue, PartPosesUseRollPitchYawAndTiltThePrincipalAxes) {
  // A plate yawed by 0.5 rad: the only part, so the principal axes are its own axes.
  const std::string yawed =
      "name: p\ndescription: d\nshape: compound\nparts:\n"
      "  - shape: box\n    size: {x: 0.2, y: 0.1, z: 0.02}\n"
      "    pose: {xyz: [0.01, 0, 0], rpy: [0, 0, 0.5]}\n"
      "mass: 1\nfriction: 0.5\n";
  const fo::ObjectSpec spec = fo::load_object_string(yawed, "yawed");
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(spec.shapes[0].pose.linear().isApprox(rz, 1e-12));
  EXPECT_TRUE(spec.inertia_axes.isApprox(rz, 1e-9)) << spec.inertia_axes;
  EXPECT_NEAR(spec.inertia_diag_kgm2.x(), (0.1 * 0.1 + 0.02 * 0.02) / 12, 1e-12);
  EXPECT_NEAR(spec.com_m.x(), 0.01, 1e-15);
  // Roll about x by pi/2 turns the capsule axis z into R z = (0, -1, 0).
  const std::string rolled =
      "name: c\ndescription: d\nshape: compound\nparts:\n"
      "  - shape: capsule\n    size: {radius: 0.01, cylinder_length: 0.05}\n"
      "    pose: {rpy: [1.5707963267948966, 0, 0]}\n"
      "density: 1000\nfriction: 0.5\n";
  const fo::ObjectSpec capsule = fo::load_object_string(rolled, "rolled");
  const Eigen::Vector3d axis = capsule.shapes[0].pose.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(axis.isApprox(Eigen::Vector3d(0, -1, 0), 1e-12)) << axis.transpose();
  // The long axis is y now: the smallest moment is about y, with object-aligned axes.
  EXPECT_LT(capsule.inertia_diag_kgm2.y(), capsule.inertia_diag_kgm2.x());
  EXPECT_NEAR(capsule.inertia_diag_kgm2.x(), capsule.inertia_diag_kgm2.z(), 1e-15);
}

TEST(Catalogue, HollowCylinderInnerMassAndShell) {
  const fo::ObjectSpec tin = fo::load_object("rattle-tin");
  ASSERT_TRUE(tin.hollow);
  EXPECT_EQ(tin.outer_shapes.size(), 1u);
  EXPECT_EQ(tin.outer_shapes[0].kind, fo::ShapeKind::Cylinder);
  EXPECT_EQ(tin.shapes.size(), 2u + 32u);  // discs + side segments
  EXPECT_EQ(tin.cavity.kind, fo::ShapeKind::Cylinder);
  EXPECT_NEAR(tin.cavity.size.x(), tin.outer_shapes[0].size.x() - tin.wall_thickness_m, 1e-15);
  // Moving the ball off the floor centre into the side wall is rejected.
  const std::vector<std::string> into_wall = {"inner_masses.0.start_position=[0.03, 0, -0.03]"};
  const std::string message = error_of([&] { fo::load_object("rattle-tin", into_wall); });
  EXPECT_NE(message.find("--set inner_masses.0.start_position"), std::string::npos) << message;
}

TEST(Catalogue, CompoundPartsGiveAllOrNoMasses) {
  const std::string two_parts =
      "name: dumbbell\ndescription: d\nshape: compound\nparts:\n"          // 1-4
      "  - shape: box\n    size: {x: 0.1, y: 0.1, z: 0.1}\n    mass: 1\n"  // 5-7
      "  - shape: box\n    size: {x: 0.1, y: 0.1, z: 0.1}\n"               // 8-9
      "    pose: {xyz: [0.3, 0, 0]}\n    density: 3000\n"                  // 10-11
      "friction: 0.5\n";                                                   // 12
  const fo::ObjectSpec spec = fo::load_object_string(two_parts, "dumbbell");
  EXPECT_DOUBLE_EQ(spec.mass_kg, 4.0);
  EXPECT_NEAR(spec.com_m.x(), 0.3 * 3.0 / 4.0, 1e-12);
  // Parallel axis about y: 2 boxes' own 2·(m (a²+c²)/12) + Σ m d², d = 0.225 and 0.075.
  const double own = (1.0 + 3.0) * (0.01 + 0.01) / 12;
  EXPECT_NEAR(spec.inertia_diag_kgm2.y(), own + 1.0 * 0.225 * 0.225 + 3.0 * 0.075 * 0.075, 1e-12);

  std::string mixed = two_parts;
  mixed.replace(mixed.find("    density: 3000\n"), 18, "");
  const std::string m1 = error_of([&] { fo::load_object_string(mixed, "mixed"); });
  EXPECT_NE(m1.find("mixed:8:"), std::string::npos) << m1;
  EXPECT_NE(m1.find("parts"), std::string::npos) << m1;

  // An object mass scales the parts' masses to that total, keeping their ratio (and the COM).
  const std::vector<std::string> total = {"object.mass=2"};
  const fo::ObjectSpec scaled = fo::load_object_string(two_parts, "scaled", total);
  EXPECT_DOUBLE_EQ(scaled.mass_kg, 2.0);
  EXPECT_NEAR(scaled.com_m.x(), spec.com_m.x(), 1e-12);
  EXPECT_NEAR(scaled.inertia_diag_kgm2.y(), spec.inertia_diag_kgm2.y() / 2, 1e-12);

  const std::string both = two_parts + "density: 2\n";
  const std::string m2 = error_of([&] { fo::load_object_string(both, "both"); });
  EXPECT_NE(m2.find("both:13:"), std::string::npos) << m2;
  EXPECT_NE(m2.find("key 'density'"), std::string::npos) << m2;
}
