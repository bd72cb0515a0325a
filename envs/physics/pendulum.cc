#include "envs/physics/pendulum.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "envs/physics/bullet_world.h"
#include "envs/physics/pendulum_render.h"

namespace gymrpc::envs {
namespace {

constexpr char kId[] = "Pendulum-v1";
constexpr double kMaxSpeed = 8.0;
constexpr double kMaxTorque = 2.0;
constexpr double kDt = 0.05;
constexpr double kMass = 1.0;
constexpr double kLength = 1.0;
constexpr double kDefaultXInit = std::numbers::pi;
constexpr double kDefaultYInit = 1.0;
constexpr int kRod = 0;

// A uniform rod of length kLength on a revolute joint at the world origin, about world -y: a
// positive joint angle turns the rod from +z towards -x, counter-clockwise in the x-z plane
// seen with x to the right and z up, which is Gymnasium's theta.
btMultiBody* AddPendulum(BulletWorld& world) {
  auto body = std::make_unique<btMultiBody>(/*n_links=*/1, /*mass=*/0.0, btVector3(0, 0, 0),
                                            /*fixedBase=*/true, /*canSleep=*/false);
  // m l^2 / 12 across the rod about its centre, m l^2 / 3 about the pivot.
  const double rod_inertia = kMass * kLength * kLength / 12.0;
  body->setupRevolute(kRod, kMass, btVector3(rod_inertia, rod_inertia, 0.0), /*parentIndex=*/-1,
                      btQuaternion::getIdentity(), btVector3(0, -1, 0), btVector3(0, 0, 0),
                      btVector3(0, 0, kLength / 2), /*disableParentCollision=*/true);
  body->finalizeMultiDof();
  return world.AddMultiBody(std::move(body));
}

Tensor Observation(const PendulumState& s) {
  return Tensor(
      DType::kFloat32, {3},
      std::vector<float>{static_cast<float>(std::cos(s.theta)),
                         static_cast<float>(std::sin(s.theta)), static_cast<float>(s.theta_dot)});
}

}  // namespace

double PendulumAngleNormalize(double x) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  // numpy's remainder: fmod, moved into [0, 2 pi) when the signs differ.
  double mod = std::fmod(x + std::numbers::pi, kTwoPi);
  if (mod < 0.0) mod += kTwoPi;
  return mod - std::numbers::pi;
}

PendulumEnv::PendulumEnv(double g)
    : EnvBase(PendulumSpec().reset_options),
      observation_space_(Space::Box({-1.0, -1.0, -kMaxSpeed}, {1.0, 1.0, kMaxSpeed}, {3})),
      action_space_(Space::Box(-kMaxTorque, kMaxTorque, {1})),
      // One internal step per env step: Gymnasium's update is one semi-implicit step of dt.
      world_(std::make_unique<BulletWorld>(g, kDt)),
      body_(AddPendulum(*world_)) {}

PendulumEnv::~PendulumEnv() = default;

PendulumState PendulumEnv::state() const {
  return {body_->getJointPos(kRod), body_->getJointVel(kRod)};
}

void PendulumEnv::set_state(const PendulumState& s) {
  body_->setJointPos(kRod, s.theta);
  body_->setJointVel(kRod, s.theta_dot);
}

ResetResult PendulumEnv::StartEpisode(const Kwargs& options) {
  const double x_init = options.GetDouble("x_init");
  const double y_init = options.GetDouble("y_init");
  // numpy's uniform(low=-high, high=high): one draw per element, in order.
  PendulumState s;
  s.theta = rng().Uniform(-x_init, x_init);
  s.theta_dot = rng().Uniform(-y_init, y_init);
  set_state(s);
  last_u_.reset();
  return ResetResult{Observation(s), {}};
}

absl::StatusOr<StepResult> PendulumEnv::Step(const Tensor& action) {
  const double u = std::clamp(action.AsDouble(0), -kMaxTorque, kMaxTorque);
  last_u_ = u;
  const PendulumState before = state();
  const double normalized = PendulumAngleNormalize(before.theta);
  // Gymnasium's order of operations, so the reward matches it to the last bit.
  const double cost =
      normalized * normalized + 0.1 * (before.theta_dot * before.theta_dot) + 0.001 * (u * u);

  body_->clearForcesAndTorques();
  body_->addJointTorque(kRod, u);
  // Bullet's step is Gymnasium's: theta' + theta'' dt, then theta + (new theta') dt.
  world_->Step(kDt);
  PendulumState after = state();
  if (std::abs(after.theta_dot) > kMaxSpeed) {
    // Gymnasium clips the velocity before the angle uses it: redo the angle with the clip.
    after.theta_dot = std::clamp(after.theta_dot, -kMaxSpeed, kMaxSpeed);
    after.theta = before.theta + after.theta_dot * kDt;
    set_state(after);
  }
  return StepResult{Observation(after), -cost, false, false, {}};
}

absl::StatusOr<RenderFrame> PendulumEnv::Render() {
  return RenderFrame(RenderPendulum(state().theta, last_u_));
}

EnvSpec PendulumSpec() {
  return EnvSpec{
      .id = kId,
      .description =
          "Gymnasium's inverted-pendulum swing-up on Bullet: a rod on a motorised pivot starts "
          "at a random angle; swing it up and hold it upright. Box(3) float32 observations "
          "[cos theta, sin theta, angular velocity]; Box(1) torque in [-2, 2]. Reward "
          "-(theta^2 + 0.1 theta_dot^2 + 0.001 u^2); never terminates; 200 steps.",
      .max_episode_steps = 200,
      .reward_threshold = std::nullopt,
      .render_modes = {"rgb_array"},
      .render_fps = 30.0,  // Gymnasium's metadata (1 / dt would be 20).
      .kwargs =
          {
              {.name = "g",
               .type = KwargType::kDouble,
               .default_value = Value(10.0),
               .description = "gravity in m/s^2 (Gymnasium's g)",
               .min = 0.0,
               .max = 1000.0},
          },
      // Gymnasium's: the half-widths of the uniform start angle and angular velocity.
      .reset_options =
          {
              {.name = "x_init",
               .type = KwargType::kDouble,
               .default_value = Value(kDefaultXInit),
               .description = "the start angle is uniform in [-x_init, x_init) (rad)"},
              {.name = "y_init",
               .type = KwargType::kDouble,
               .default_value = Value(kDefaultYInit),
               .description = "the start angular velocity is uniform in [-y_init, y_init) (rad/s)"},
          },
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakePendulum(const Kwargs& kwargs) {
  return std::make_unique<PendulumEnv>(kwargs.GetDouble("g"));
}

}  // namespace gymrpc::envs
