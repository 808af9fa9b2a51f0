// Internal: how an executed grasp is judged (docs/CONVENTIONS.md §12), the one home for Table II
// and `bench grasp --judge`: physics (a MuJoCo lift), geometric (grasp::execute_grasp's contact
// rules), force-closure (grasp::force_closure at a given μ).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/app.hpp"
#include "grasp/grasp.hpp"
#include "physics/physics.hpp"

namespace symgrasp::app {

/// The judges in their default order (physics first).
const std::vector<std::string>& judge_names();

/// What planning sees of a perceived clutter object (Table II, the Python module): the box of its
/// points in world x-y, from the table (z = `table_z`) up to its highest point, grown by `margin`
/// (the unseen back is unknown: a box is the conservative stand-in). Metres, world frame.
Mesh clutter_box(const Cloud& cloud, double table_z, double margin);

/// The grasps Table II plans on a completion: the superquadric candidates for a superquadric
/// (plan_superquadric on its frame and half axes), else plan() with the completion's family
/// (rotational, linear or none) drawing from `rng`.
grasp::GraspPlan plan_on_completion(const grasp::GraspPlanner& planner, const pipeline::Completion& completion,
                                    RandomStream& rng);

/// One judge's verdict on one execution.
struct Judgement {
  bool success = false;
  std::string failure;              ///< empty on success
  bool void_trial = false;          ///< the physics engine reported an error or warning
  std::optional<double> width, moment_arm;      ///< m, geometric
  std::optional<double> mu_closure;             ///< force-closure: smallest μ of the grid in closure (NaN: none)
  std::optional<physics::TrialOutcome> physics; ///< physics
};

/// The true world executions are judged in: the object (world frame, with its physics model where
/// a physics judge is asked for) and the clutter, built once and judged many times.
class ExecutionJudge {
 public:
  /// \param judges names from judge_names(). \param spec, object_mesh the object (object frame).
  /// \param world_T_object where it stands. \param clutter meshes (object frame) and their poses.
  ExecutionJudge(std::vector<std::string> judges, const io::ObjectSpec& spec, const Mesh& object_mesh,
                 const Pose& world_T_object, const std::vector<std::pair<Mesh, Pose>>& clutter,
                 grasp::GripperGeometry gripper, grasp::ExecutionOptions execution, physics::PhysicsOptions physics,
                 double closure_friction = 0.5);
  const std::vector<std::string>& judges() const { return judges_; }
  /// `planned` executed with the gripper moved by `error`, judged by `judge`.
  Judgement judge(const std::string& judge, const grasp::Grasp& planned, const Pose& error) const;

 private:
  std::vector<std::string> judges_;
  std::unique_ptr<grasp::CollisionMesh> truth_;
  Vec3 centre_of_mass_;
  std::vector<std::unique_ptr<grasp::CollisionMesh>> clutter_;
  grasp::Obstacles obstacles_;  // true table (z = 0) and clutter
  physics::PhysicsModel model_;
  physics::PhysicsScene world_;
  grasp::GripperGeometry gripper_;
  grasp::ExecutionOptions execution_;
  physics::PhysicsOptions physics_;
  double closure_friction_;
};

}  // namespace symgrasp::app
