// How an executed grasp is judged (judges.hpp).
#include "app/judges.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "pipeline/pipeline.hpp"

namespace symgrasp::app {

Mesh clutter_box(const Cloud& cloud, double table_z, double margin) {
  const Box3 b = bounding_box(cloud.points);
  Mesh m = make_extruded_polygon({{b.min.x() - margin, b.min.y() - margin},
                                  {b.max.x() + margin, b.min.y() - margin},
                                  {b.max.x() + margin, b.max.y() + margin},
                                  {b.min.x() - margin, b.max.y() + margin}},
                                 b.max.z() + margin - table_z);
  for (Vec3& v : m.vertices) v.z() += table_z;
  return m;
}

grasp::GraspPlan plan_on_completion(const grasp::GraspPlanner& planner, const pipeline::Completion& completion,
                                    RandomStream& rng) {
  return completion.superquadric ? planner.plan_superquadric(completion.superquadric->shape.world_T_sq,
                                                             completion.superquadric->shape.size)
                                 : planner.plan(completion.family, rng);
}

const std::vector<std::string>& judge_names() {
  static const std::vector<std::string> names{"physics", "geometric", "force-closure"};
  return names;
}

ExecutionJudge::ExecutionJudge(std::vector<std::string> judges, const io::ObjectSpec& spec, const Mesh& object_mesh,
                               const Pose& world_T_object, const std::vector<std::pair<Mesh, Pose>>& clutter,
                               grasp::GripperGeometry gripper, grasp::ExecutionOptions execution,
                               physics::PhysicsOptions physics, double closure_friction)
    : judges_(std::move(judges)), gripper_(gripper), execution_(execution), physics_(physics),
      closure_friction_(closure_friction) {
  const Mesh truth = transformed(object_mesh, world_T_object);
  truth_ = std::make_unique<grasp::CollisionMesh>(truth);
  centre_of_mass_ = grasp::centre_of_mass(truth);
  for (const auto& [mesh, pose] : clutter) {
    clutter_.push_back(std::make_unique<grasp::CollisionMesh>(transformed(mesh, pose)));
    obstacles_.clutter.push_back(clutter_.back().get());
  }
  if (std::find(judges_.begin(), judges_.end(), "physics") == judges_.end()) return;
  // The physics judge's world: the object as its convex pieces (or why it has none), the clutter
  // as convex hulls, where they stand.
  model_ = physics::physics_model(spec, object_mesh);
  world_.object.pieces = model_.pieces;
  world_.object.mass = model_.volume * physics_.object_density;
  world_.object.world_T_body = world_T_object;
  for (const auto& [mesh, pose] : clutter) {
    physics::RigidBody b;
    b.pieces = {physics::ConvexPiece{mesh.vertices}};
    b.world_T_body = pose;
    world_.obstacles.push_back(std::move(b));
  }
}

Judgement ExecutionJudge::judge(const std::string& judge, const grasp::Grasp& planned, const Pose& error) const {
  Judgement j;
  if (judge == "geometric") {
    const grasp::Execution x =
        grasp::execute_grasp(planned, *truth_, centre_of_mass_, obstacles_, gripper_, execution_, error);
    j.success = x.success;
    j.failure = x.failure;
    j.width = x.width;
    j.moment_arm = x.moment_arm;
  } else if (judge == "force-closure") {  // the contacts only: the approach is not judged
    const grasp::ForceClosure fc = grasp::force_closure(planned, *truth_, gripper_, error);
    j.mu_closure = fc.mu_grid;
    j.success = fc.contact && fc.mu_grid <= closure_friction_ + 1e-12;
    j.failure = !fc.contact ? "a finger missed the object"
                : j.success ? ""
                            : fmt::format("not in force closure at mu {:.1f}", closure_friction_);
  } else if (judge == "physics") {
    if (!model_.reason.empty()) {
      j.failure = model_.reason;
      return j;
    }
    const double opening = std::min(gripper_.max_aperture, planned.opening > 0.0 ? planned.opening : gripper_.max_aperture);
    j.physics = physics::simulate_grasp(world_, gripper_, error * planned.world_T_tcp(), opening, physics_);
    j.success = j.physics->success;
    j.failure = j.physics->failure;
    j.void_trial = j.failure.rfind("simulation: ", 0) == 0;  // a MuJoCo error or warning
  } else {
    throw std::logic_error("unknown judge " + judge);
  }
  return j;
}

}  // namespace symgrasp::app
