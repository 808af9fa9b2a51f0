// The physics module's only translation unit with MuJoCo: the scene as MJCF text loaded from a
// virtual file system, the hand driven along the grasp's path, the outcome read off the contacts.
// MuJoCo 2.2.2 as Debian ships it (docs/BUILDING.md, pitfall 16): no mj_loadXMLString, no gravity
// compensation; its default error handler exits the process, so ours throws.
#include "physics/physics.hpp"

#include <mujoco/mujoco.h>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace symgrasp::physics {
namespace {

constexpr double kGravity = 9.81;
constexpr double kPadRadius = 0.005;  // m, the spherical pad on each finger's inner face
constexpr double kPadRelief = 0.001;  // m it stands proud of the face

/// A MuJoCo error (its handler must not return): thrown through MuJoCo's C frames, which Debian
/// builds with unwind tables.
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

thread_local std::string* t_warnings = nullptr;  // the running trial's warning sink

[[noreturn]] void throw_mujoco_error(const char* message) { throw MujocoError(std::string("MuJoCo: ") + message); }

void record_mujoco_warning(const char* message) {
  if (t_warnings) *t_warnings += std::string(t_warnings->empty() ? "" : "; ") + message;
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = record_mujoco_warning;
  });
}

struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

/// Compiles MJCF text as the one file of a heap-allocated virtual file system (mjVFS is 2 MB; this
/// MuJoCo has no mj_loadXMLString); the error handlers are installed first.
/// \throws MujocoError naming `what` when it does not compile.
ModelPtr load_model(const std::string& xml, const std::string& what) {
  install_handlers();
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* file = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, int(xml.size())) != 0) throw MujocoError("MuJoCo: cannot allocate the VFS file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr m(mj_loadXML(file, vfs.get(), error, sizeof error));
  if (!m) throw MujocoError("MuJoCo cannot compile " + what + ": " + error);
  return m;
}

std::string number(double x) { return fmt::format("{:.9g}", x); }
std::string vec(const Vec3& v) { return number(v.x()) + " " + number(v.y()) + " " + number(v.z()); }
std::string quat(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  return number(q.w()) + " " + number(q.x()) + " " + number(q.y()) + " " + number(q.z());
}

void check_finite(const Pose& T, const char* what) {
  if (!T.matrix().allFinite()) throw std::invalid_argument(std::string("simulate_grasp: ") + what + " is not finite");
}

void check_body(const RigidBody& b, const std::string& what, bool free) {
  if (b.pieces.empty()) throw std::invalid_argument("simulate_grasp: " + what + " has no convex piece");
  check_finite(b.world_T_body, what.c_str());
  for (const ConvexPiece& p : b.pieces) {
    if (p.vertices.size() < 4)
      throw std::invalid_argument("simulate_grasp: a piece of " + what + " has " + std::to_string(p.vertices.size()) +
                                  " vertices (a convex piece needs at least 4)");
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : p.vertices) {
      if (!v.allFinite()) throw std::invalid_argument("simulate_grasp: a vertex of " + what + " is not finite");
      mean += v;
    }
    mean /= double(p.vertices.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vec3& v : p.vertices) cov += (v - mean) * (v - mean).transpose();
    // A flat piece has no volume to collide with (and qhull refuses it): 0.1 mm thickness at least.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / double(p.vertices.size()), Eigen::EigenvaluesOnly);
    if (!(std::sqrt(std::max(0.0, eig.eigenvalues()(0))) > 1e-4))
      throw std::invalid_argument("simulate_grasp: a piece of " + what + " is flat (its vertices lie in a plane)");
  }
  if (free && !(b.mass > 0.0 && std::isfinite(b.mass)))
    throw std::invalid_argument("simulate_grasp: the object's mass must be > 0, got " + std::to_string(b.mass));
}

std::string mesh_asset(const std::string& name, const ConvexPiece& piece) {
  std::string s = "    <mesh name=\"" + name + "\" vertex=\"";
  for (std::size_t i = 0; i < piece.vertices.size(); ++i) s += (i ? " " : "") + vec(piece.vertices[i]);
  return s + "\"/>\n";
}

/// Duration of a move over `distance` at most `speed`, speeding up and slowing down at `accel`.
double trapezoid_duration(double distance, double speed, double accel) {
  const double ramp = speed / accel;
  if (accel * ramp * ramp >= distance) return 2.0 * std::sqrt(distance / accel);  // triangular profile
  return 2.0 * ramp + (distance - accel * ramp * ramp) / speed;
}

/// Position at time t of that move.
double trapezoid_position(double t, double distance, double speed, double accel) {
  const double T = trapezoid_duration(distance, speed, accel);
  const double peak = std::min(speed, std::sqrt(distance * accel));
  const double ramp = peak / accel;
  if (t <= 0.0) return 0.0;
  if (t >= T) return distance;
  if (t < ramp) return 0.5 * accel * t * t;
  if (t > T - ramp) return distance - 0.5 * accel * (T - t) * (T - t);
  return 0.5 * accel * ramp * ramp + peak * (t - ramp);
}

/// The hand's starting pose: the TCP backed off along its approach (z) by the pre-grasp distance.
Vec3 pregrasp_position(const Pose& world_T_tcp, const PhysicsOptions& o) {
  return world_T_tcp.translation() - o.pregrasp_distance * world_T_tcp.linear().col(2);
}

}  // namespace

std::string scene_mjcf(const PhysicsScene& scene, const grasp::GripperGeometry& g, const Pose& world_T_tcp,
                       double opening, const PhysicsOptions& o) {
  std::string x;
  x += "<mujoco model=\"symgrasp_grasp\">\n";
  x += "  <compiler angle=\"radian\" exactmeshinertia=\"true\"/>\n";
  x += fmt::format("  <option timestep=\"{}\" gravity=\"0 0 {}\" cone=\"elliptic\" impratio=\"{}\">\n"
                   "    <flag multiccd=\"enable\"/>\n  </option>\n",
                   number(o.timestep), number(-kGravity), number(o.impratio));
  std::size_t pieces = scene.object.pieces.size();
  for (const RigidBody& b : scene.obstacles) pieces += b.pieces.size();
  const std::size_t extra = pieces > 0 ? pieces - 1 : 0;
  x += fmt::format("  <size nconmax=\"{}\" njmax=\"{}\"/>\n", std::size_t(o.max_contacts) + 4 * extra,
                   std::size_t(o.max_constraints) + 16 * extra);
  x += fmt::format("  <default>\n    <geom solref=\"{} {}\" solimp=\"{} {} {}\" friction=\"{} {} 0.0001\" condim=\"3\"/>\n"
                   "  </default>\n",
                   number(o.solref_timeconst), number(o.solref_dampratio), number(o.solimp_d0), number(o.solimp_dwidth),
                   number(o.solimp_width), number(o.friction), number(o.torsional_friction));
  x += "  <asset>\n";
  for (std::size_t k = 0; k < scene.object.pieces.size(); ++k) x += mesh_asset(fmt::format("piece_{}", k), scene.object.pieces[k]);
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j)
    for (std::size_t k = 0; k < scene.obstacles[j].pieces.size(); ++k)
      x += mesh_asset(fmt::format("obstacle_{}_{}", j, k), scene.obstacles[j].pieces[k]);
  x += "  </asset>\n  <worldbody>\n";
  x += "    <geom name=\"table\" type=\"box\" size=\"2 2 0.05\" pos=\"0 0 -0.05\"/>\n";
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j)
    for (std::size_t k = 0; k < scene.obstacles[j].pieces.size(); ++k)
      x += fmt::format("    <geom name=\"obstacle_{0}_{1}\" type=\"mesh\" mesh=\"obstacle_{0}_{1}\" pos=\"{2}\" quat=\"{3}\"/>\n", j,
                       k, vec(scene.obstacles[j].world_T_body.translation()), quat(scene.obstacles[j].world_T_body));
  x += fmt::format("    <body name=\"object\" pos=\"{}\" quat=\"{}\">\n      <freejoint name=\"object\"/>\n",
                   vec(scene.object.world_T_body.translation()), quat(scene.object.world_T_body));
  // Density 1000 here; simulate_grasp scales mass and inertia to the object's mass after compiling.
  for (std::size_t k = 0; k < scene.object.pieces.size(); ++k)
    x += fmt::format("      <geom name=\"piece_{0}\" type=\"mesh\" mesh=\"piece_{0}\" density=\"1000\"/>\n", k);
  x += "    </body>\n";
  // The hand: three world-axis slides (position-controlled, force-limited) carrying the TCP frame,
  // the palm behind the fingers, and two finger slides along the closing direction (inward).
  const double finger_zc = g.tip_depth - 0.5 * g.finger_length;
  const double palm_zc = g.tip_depth - g.finger_length - 0.5 * g.palm_depth;
  x += fmt::format("    <body name=\"hand\" pos=\"{}\">\n", vec(pregrasp_position(world_T_tcp, o)));
  x += "      <inertial pos=\"0 0 0\" mass=\"0.01\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n";
  for (const char* axis : {"x", "y", "z"})
    x += fmt::format("      <joint name=\"hand_{0}\" type=\"slide\" axis=\"{1}\" damping=\"{2}\"/>\n", axis,
                     std::string(axis) == "x" ? "1 0 0" : std::string(axis) == "y" ? "0 1 0" : "0 0 1",
                     number(o.hand_damping));
  x += fmt::format("      <body name=\"tcp\" quat=\"{}\">\n", quat(world_T_tcp));
  x += fmt::format("        <geom name=\"palm\" type=\"box\" size=\"{} {} {}\" pos=\"0 0 {}\" mass=\"{}\"/>\n",
                   number(0.5 * g.palm_width), number(0.5 * g.max_aperture + g.finger_thickness), number(0.5 * g.palm_depth),
                   number(palm_zc), number(o.hand_mass));
  for (int f = 0; f < 2; ++f) {
    const double side = f == 0 ? -1.0 : 1.0;  // finger 0 on −y, finger 1 on +y
    // The finger a box (it pushes what it meets on the way); its pad a sphere at the grasp centre's
    // height standing kPadRelief proud of the inner face, so that a squeezed face is touched at one
    // point whose torsional friction is the documented one (a box pad's patch of contacts would
    // resist turning with its sliding friction instead).
    const double pad_y = -side * (0.5 * g.finger_thickness + kPadRelief - kPadRadius);  // in the finger body
    x += fmt::format("        <body name=\"finger_{0}\" pos=\"0 {1} {2}\">\n"
                     "          <joint name=\"finger_{0}\" type=\"slide\" axis=\"0 {3} 0\" limited=\"true\" range=\"0 {4}\" "
                     "armature=\"{5}\" damping=\"{6}\"/>\n"
                     "          <geom name=\"finger_box_{0}\" type=\"box\" size=\"{7} {8} {9}\" mass=\"{10}\"/>\n"
                     "          <geom name=\"pad_{0}\" type=\"sphere\" size=\"{11}\" pos=\"0 {12} {13}\" mass=\"0.001\" condim=\"4\"/>\n"
                     "        </body>\n",
                     f, number(side * (0.5 * opening + 0.5 * g.finger_thickness)), number(finger_zc), number(-side),
                     number(0.5 * opening), number(o.finger_armature), number(o.finger_damping), number(0.5 * g.finger_width),
                     number(0.5 * g.finger_thickness), number(0.5 * g.finger_length), number(o.finger_mass),
                     number(kPadRadius), number(pad_y), number(-finger_zc));
  }
  x += "      </body>\n    </body>\n  </worldbody>\n  <actuator>\n";
  for (const char* axis : {"x", "y", "z"})
    x += fmt::format("    <position name=\"hand_{0}\" joint=\"hand_{0}\" kp=\"{1}\" forcelimited=\"true\" forcerange=\"{2} {3}\"/>\n",
                     axis, number(o.hand_stiffness), number(-o.hand_force_limit), number(o.hand_force_limit));
  // kp so that the force saturates at the limit once the target is 4 cm past the finger.
  for (int f = 0; f < 2; ++f)
    x += fmt::format("    <position name=\"finger_{0}\" joint=\"finger_{0}\" kp=\"{1}\" forcelimited=\"true\" forcerange=\"{2} {3}\"/>\n",
                     f, number(o.finger_force / 0.04), number(-o.finger_force), number(o.finger_force));
  x += "  </actuator>\n</mujoco>\n";
  return x;
}

std::vector<std::vector<std::array<Vec3, 3>>> hull_faces(const std::vector<ConvexPiece>& pieces) {
  RigidBody body;
  body.pieces = pieces;
  body.mass = 1.0;
  check_body(body, "the pieces", true);
  std::string xml = "<mujoco>\n  <asset>\n";
  for (std::size_t k = 0; k < pieces.size(); ++k) xml += mesh_asset(fmt::format("piece_{}", k), pieces[k]);
  xml += "  </asset>\n  <worldbody>\n";
  for (std::size_t k = 0; k < pieces.size(); ++k)
    xml += fmt::format("    <geom name=\"piece_{0}\" type=\"mesh\" mesh=\"piece_{0}\"/>\n", k);
  xml += "  </worldbody>\n</mujoco>\n";
  const ModelPtr m = load_model(xml, "the pieces");
  std::vector<std::vector<std::array<Vec3, 3>>> out(pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const int geom = int(k), mesh = m->geom_dataid[geom];
    const int adr = m->mesh_graphadr[mesh];
    if (adr < 0) throw std::runtime_error("MuJoCo built no convex hull for a piece");
    // MuJoCo moves a mesh into its inertial frame; the geom's pose puts it back.
    Pose T = Pose::Identity();
    const mjtNum* q = m->geom_quat + 4 * geom;
    T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    T.translation() = Vec3(m->geom_pos[3 * geom], m->geom_pos[3 * geom + 1], m->geom_pos[3 * geom + 2]);
    const int* graph = m->mesh_graph + adr;
    const int numvert = graph[0], numface = graph[1];
    const int* face = graph + 2 + 3 * numvert + 3 * numface;  // after vert_edgeadr, vert_globalid, edge_localid
    auto vertex = [&](int id) {
      const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + id);
      return Vec3(T * Vec3(v[0], v[1], v[2]));
    };
    Vec3 centre = Vec3::Zero();
    for (const Vec3& v : pieces[k].vertices) centre += v;
    centre /= double(pieces[k].vertices.size());
    for (int f = 0; f < numface; ++f) {
      std::array<Vec3, 3> tri{vertex(face[3 * f]), vertex(face[3 * f + 1]), vertex(face[3 * f + 2])};
      if ((tri[1] - tri[0]).cross(tri[2] - tri[0]).dot(tri[0] - centre) < 0.0) std::swap(tri[1], tri[2]);
      out[k].push_back(tri);
    }
  }
  return out;
}

namespace {

/// \throws std::invalid_argument for an unusable object, obstacle, grasp pose or opening.
void check_trial(const PhysicsScene& scene, const grasp::GripperGeometry& g, const Pose& world_T_tcp, double opening) {
  check_body(scene.object, "the object", true);
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j) check_body(scene.obstacles[j], fmt::format("obstacle {}", j), false);
  check_finite(world_T_tcp, "the grasp pose");
  if (!(opening > 0.0 && opening <= g.max_aperture + 1e-12))
    throw std::invalid_argument(fmt::format("simulate_grasp: opening {} m outside (0, {}]", opening, g.max_aperture));
}

/// One trial's compiled scene: MuJoCo's model and data, the ids the trial drives and reads, the
/// hand's targets, and what the hand has hit so far.
struct GraspSim {
  ModelPtr m;
  std::unique_ptr<mjData, DataDeleter> d;
  const PhysicsOptions* o = nullptr;
  double opening = 0.0;  // m, the jaws' opening at the start
  int object = -1, hand = -1, table = -1, tcp = -1;
  int act_hand[3], act_finger[2], jnt_finger[2], pad[2];
  double sag = 0.0;  // m the hand's z target is raised by: its weight held by its z slide
  Vec3 hand_target = Vec3::Zero();  // displacement of the hand from its start, world frame
  double finger_target = 0.0;
  bool hit_table = false, hit_clutter = false;

  bool is_hand(int geom) const {
    for (int b = m->geom_bodyid[geom]; b > 0; b = m->body_parentid[b])
      if (b == hand) return true;
    return false;
  }
  bool is_object(int geom) const { return m->geom_bodyid[geom] == object; }
  /// Records the hand's contacts with the table and the clutter.
  void scan_contacts() {
    for (int c = 0; c < d->ncon; ++c) {
      const int a = d->contact[c].geom1, b = d->contact[c].geom2;
      for (const auto& [h, other] : {std::pair<int, int>{a, b}, std::pair<int, int>{b, a}}) {
        if (!is_hand(h) || is_hand(other)) continue;
        if (other == table) hit_table = true;
        else if (!is_object(other)) hit_clutter = true;
      }
    }
  }
  /// Whether finger f's pad or the finger itself touches the object.
  bool finger_touches(int f) const {
    const int finger = m->geom_bodyid[pad[f]];
    for (int c = 0; c < d->ncon; ++c) {
      const int a = d->contact[c].geom1, b = d->contact[c].geom2;
      if ((m->geom_bodyid[a] == finger && is_object(b)) || (m->geom_bodyid[b] == finger && is_object(a))) return true;
    }
    return false;
  }
  Vec3 object_position() const { return Vec3(d->xpos[3 * object], d->xpos[3 * object + 1], d->xpos[3 * object + 2]); }
  /// The object frame's z axis in the world (xmat row-major).
  Vec3 object_up() const {
    const mjtNum* R = d->xmat + 9 * object;
    return Vec3(R[2], R[5], R[8]);
  }
  Pose pose_of(int body) const {
    Pose T = Pose::Identity();
    const mjtNum* R = d->xmat + 9 * body;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[3 * r + c];
    T.translation() = Vec3(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
    return T;
  }
  /// Appends the scene after a stage to the outcome's frames.
  void record(TrialOutcome& out) const {
    out.frames.push_back({pose_of(object), pose_of(tcp),
                          opening - d->qpos[m->jnt_qposadr[jnt_finger[0]]] - d->qpos[m->jnt_qposadr[jnt_finger[1]]]});
  }
  /// One time step toward the current targets; `watch_hand`: then records what the hand hits.
  void step(bool watch_hand) {
    for (int k = 0; k < 3; ++k) d->ctrl[act_hand[k]] = hand_target[k] + (k == 2 ? sag : 0.0);
    for (int f = 0; f < 2; ++f) d->ctrl[act_finger[f]] = finger_target;
    mj_step(m.get(), d.get());
    if (watch_hand) scan_contacts();
  }
  void run_for(double seconds, bool watch_hand) {
    const int n = int(std::ceil(seconds / o->timestep - 1e-9));
    for (int i = 0; i < n; ++i) step(watch_hand);
  }
};

/// Scene build: the MJCF compiled, the object's mass set (uniform density, so mass and inertia
/// scale together), the simulation data allocated and the ids looked up.
GraspSim build_scene(const PhysicsScene& scene, const grasp::GripperGeometry& g, const Pose& world_T_tcp,
                     double opening, const PhysicsOptions& o) {
  GraspSim s;
  s.m = load_model(scene_mjcf(scene, g, world_T_tcp, opening, o), "the scene");
  mjModel* m = s.m.get();
  s.o = &o;
  s.opening = opening;
  s.object = mj_name2id(m, mjOBJ_BODY, "object");
  const double scale = scene.object.mass / m->body_mass[s.object];
  m->body_mass[s.object] *= scale;
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * s.object + k] *= scale;
  s.d.reset(mj_makeData(m));
  if (!s.d) throw MujocoError("MuJoCo: cannot allocate the simulation data");
  s.hand = mj_name2id(m, mjOBJ_BODY, "hand");
  s.table = mj_name2id(m, mjOBJ_GEOM, "table");
  for (int k = 0; k < 3; ++k) s.act_hand[k] = mj_name2id(m, mjOBJ_ACTUATOR, (std::string("hand_") + "xyz"[k]).c_str());
  for (int f = 0; f < 2; ++f) {
    const std::string name = "finger_" + std::to_string(f);
    s.act_finger[f] = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    s.jnt_finger[f] = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    s.pad[f] = mj_name2id(m, mjOBJ_GEOM, ("pad_" + std::to_string(f)).c_str());
  }
  s.sag = m->body_subtreemass[s.hand] * kGravity / o.hand_stiffness;
  s.tcp = mj_name2id(m, mjOBJ_BODY, "tcp");
  return s;
}

/// The object's pose after settling, which the later stages are measured from.
struct Rest {
  Vec3 position, up;
};

/// Stage 1: the object settles on the table, the hand waiting at the pre-grasp pose.
Rest settle(GraspSim& s, TrialOutcome& out) {
  s.run_for(s.o->settle_time, false);
  const Rest rest{s.object_position(), s.object_up()};
  s.record(out);
  return rest;
}

/// Stage 2: the approach along the TCP's z at approach_speed, then 0.05 s to come to rest.
/// \return the object's tilt by then, deg.
double approach(GraspSim& s, const Pose& world_T_tcp, const Rest& rest, TrialOutcome& out) {
  const PhysicsOptions& o = *s.o;
  const Vec3 approach = world_T_tcp.linear().col(2);
  const int approach_steps = int(std::ceil(o.pregrasp_distance / (o.approach_speed * o.timestep)));
  for (int i = 1; i <= approach_steps; ++i) {
    s.hand_target = approach * std::min(o.pregrasp_distance, o.approach_speed * o.timestep * i);
    s.step(true);
  }
  s.run_for(0.05, true);
  const Vec3 approached = s.object_position();
  s.record(out);
  out.approach_displacement = (approached - rest.position).norm();
  return std::acos(std::clamp(s.object_up().dot(rest.up), -1.0, 1.0)) * 180.0 / kPi;
}

/// Stage 3: the jaws close until both fingers stall (for at least the stall time) or the timeout.
/// \return whether both fingers touch the object then.
bool close_gripper(GraspSim& s, TrialOutcome& out) {
  const PhysicsOptions& o = *s.o;
  s.finger_target = 0.5 * s.opening + 0.04;
  double slow = 0.0, closing = 0.0;
  while (closing < o.close_timeout) {
    s.step(true);
    closing += o.timestep;
    const bool still = std::abs(s.d->qvel[s.m->jnt_dofadr[s.jnt_finger[0]]]) < o.stall_speed &&
                       std::abs(s.d->qvel[s.m->jnt_dofadr[s.jnt_finger[1]]]) < o.stall_speed;
    slow = still ? slow + o.timestep : 0.0;
    if (slow >= o.stall_time) break;
  }
  s.record(out);
  out.closed_width = out.frames.back().opening;
  return s.finger_touches(0) && s.finger_touches(1);
}

/// Stages 4 and 5: the lift along world z on the trapezoidal profile, then the hold; the final
/// rise and tilt go into `out`. \return the rise at the end of the lift, m.
double lift_and_hold(GraspSim& s, const Rest& rest, TrialOutcome& out) {
  const PhysicsOptions& o = *s.o;
  const Vec3 lift_from = s.hand_target;
  const double lift_duration = trapezoid_duration(o.lift_height, o.lift_speed, o.lift_acceleration);
  const int lift_steps = int(std::ceil(lift_duration / o.timestep - 1e-9));
  for (int i = 1; i <= lift_steps; ++i) {
    const double t = std::min(lift_duration, o.timestep * i);
    s.hand_target = lift_from + Vec3(0, 0, trapezoid_position(t, o.lift_height, o.lift_speed, o.lift_acceleration));
    s.step(false);
  }
  const double rise_lifted = s.object_position().z() - rest.position.z();
  s.record(out);
  s.run_for(o.hold_time, false);
  s.record(out);
  out.rise = s.object_position().z() - rest.position.z();
  out.tilt_deg = std::acos(std::clamp(s.object_up().dot(rest.up), -1.0, 1.0)) * 180.0 / kPi;
  out.simulated_s = s.d->time;
  return rise_lifted;
}

/// What the stages saw, for the verdict.
struct Observed {
  double approach_tilt_deg = 0.0;  ///< the object's tilt after the approach
  bool touching_closed = false;    ///< both fingers on the object once closed
  bool hit_table = false;          ///< the hand touched the table before the lift
  bool hit_before_lift = false;    ///< ... the table or clutter
  double rise_lifted = 0.0;        ///< m, the object's rise at the end of the lift
  bool touching = false;           ///< both fingers on the object at the end
};

/// Appends MuJoCo's counted warnings of the run (contact or constraint buffers full, bad state,
/// bad inertia) to `warnings`, unless a warning is already there.
void add_mujoco_warnings(const mjData& d, std::string& warnings) {
  for (int w : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_INERTIA})
    if (d.warning[w].number > 0 && warnings.find("warning") == std::string::npos)
      warnings += fmt::format("{}MuJoCo warning {} ({} times)", warnings.empty() ? "" : "; ", w, d.warning[w].number);
}

/// The verdict: void on a warning, success when lifted and held by both fingers, else the first
/// stage that explains the failure.
void judge(const Observed& seen, const std::string& warnings, const PhysicsOptions& o, TrialOutcome& out) {
  if (!warnings.empty()) {
    out.failure = "simulation: " + warnings;
  } else if (out.rise >= o.success_rise && seen.touching) {
    out.success = true;
  } else if (seen.hit_before_lift) {
    out.failure = seen.hit_table ? "the hand hit the table" : "the hand hit clutter";
  } else if (out.approach_displacement > o.approach_displacement_max || seen.approach_tilt_deg > o.approach_tilt_max_deg) {
    out.failure = "pushed or knocked over while approaching";
  } else if (!seen.touching_closed) {
    out.failure = "a finger missed the object";
  } else if (seen.rise_lifted < o.success_rise) {
    out.failure = "slipped while lifting";
  } else {
    out.failure = "dropped while holding";
  }
}

}  // namespace

TrialOutcome simulate_grasp(const PhysicsScene& scene, const grasp::GripperGeometry& g, const Pose& world_T_tcp,
                            double opening, const PhysicsOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  check_trial(scene, g, world_T_tcp, opening);
  TrialOutcome out;
  std::string warnings;
  t_warnings = &warnings;
  struct Reset {
    ~Reset() { t_warnings = nullptr; }
  } reset;
  try {
    GraspSim s = build_scene(scene, g, world_T_tcp, opening, o);
    const Rest rest = settle(s, out);
    Observed seen;
    seen.approach_tilt_deg = approach(s, world_T_tcp, rest, out);
    seen.touching_closed = close_gripper(s, out);
    seen.hit_table = s.hit_table;
    seen.hit_before_lift = s.hit_table || s.hit_clutter;
    seen.rise_lifted = lift_and_hold(s, rest, out);
    seen.touching = s.finger_touches(0) && s.finger_touches(1);
    add_mujoco_warnings(*s.d, warnings);
    judge(seen, warnings, o, out);
  } catch (const MujocoError& e) {
    out.success = false;
    out.failure = std::string("simulation: ") + e.what();
  }
  out.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace symgrasp::physics
