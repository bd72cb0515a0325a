#include "envs/physics/cart_pole.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "envs/physics/bullet_world.h"
#include "envs/physics/cart_pole_equations.h"
#include "envs/physics/cart_pole_render.h"

namespace gymrpc::envs {
namespace {

constexpr char kId[] = "CartPole-v1";
constexpr double kGravity = 9.8;
constexpr double kCartMass = 1.0;
constexpr double kPoleMass = 0.1;
constexpr double kHalfLength = 0.5;  // Gymnasium's `length`: half the pole's length.
constexpr double kForce = 10.0;
constexpr double kTau = 0.02;
constexpr double kXThreshold = 2.4;
constexpr double kThetaThreshold = 12 * 2 * std::numbers::pi / 360;
constexpr double kDefaultLow = -0.05;
constexpr double kDefaultHigh = 0.05;
constexpr int kCart = 0;
constexpr int kPole = 1;

// The cart on a prismatic joint along world x, the pole a uniform rod of length
// 2 * kHalfLength on a revolute joint about world y at the cart's centre. A positive joint angle
// turns the rod from +z towards +x, which is Gymnasium's theta.
btMultiBody* AddCartPole(BulletWorld& world) {
  auto body = std::make_unique<btMultiBody>(/*n_links=*/2, /*mass=*/0.0, btVector3(0, 0, 0),
                                            /*fixedBase=*/true, /*canSleep=*/false);
  // The cart only translates, so its inertia never enters the dynamics; a 0.4 x 0.3 x 0.24 m
  // box (the frame's cart) keeps it physical.
  const btVector3 cart_inertia =
      kCartMass / 12.0 *
      btVector3(0.3 * 0.3 + 0.24 * 0.24, 0.4 * 0.4 + 0.24 * 0.24, 0.4 * 0.4 + 0.3 * 0.3);
  body->setupPrismatic(kCart, kCartMass, cart_inertia, /*parent=*/-1, btQuaternion::getIdentity(),
                       btVector3(1, 0, 0), btVector3(0, 0, 0), btVector3(0, 0, 0),
                       /*disableParentCollision=*/true);
  // A thin rod along its link's z: m (2 l)^2 / 12 = m l^2 / 3 about its centre across the rod,
  // which makes the inertia about the hinge 4/3 m l^2, Gymnasium's 4/3 factor.
  const double rod_inertia = kPoleMass * kHalfLength * kHalfLength / 3.0;
  body->setupRevolute(kPole, kPoleMass, btVector3(rod_inertia, rod_inertia, 0.0), kCart,
                      btQuaternion::getIdentity(), btVector3(0, 1, 0), btVector3(0, 0, 0),
                      btVector3(0, 0, kHalfLength), /*disableParentCollision=*/true);
  body->finalizeMultiDof();
  return world.AddMultiBody(std::move(body));
}

Tensor Observation(const CartPoleState& s) {
  return Tensor(DType::kFloat32, {4},
                std::vector<float>{static_cast<float>(s.x), static_cast<float>(s.x_dot),
                                   static_cast<float>(s.theta), static_cast<float>(s.theta_dot)});
}

Space ObservationSpace() {
  const double inf = std::numeric_limits<double>::infinity();
  return Space::Box({-2 * kXThreshold, -inf, -2 * kThetaThreshold, -inf},
                    {2 * kXThreshold, inf, 2 * kThetaThreshold, inf}, {4});
}

}  // namespace

CartPoleEnv::CartPoleEnv(CartPoleIntegrator integrator, bool continuous, bool sutton_barto_reward,
                         CartPolePhysics physics)
    : EnvBase(CartPoleSpec().reset_options),
      integrator_(integrator),
      physics_(physics),
      continuous_(continuous),
      sutton_barto_reward_(sutton_barto_reward),
      observation_space_(ObservationSpace()),
      action_space_(continuous ? Space::Box(-1.0, 1.0, {1}) : Space::Discrete(2)),
      // One internal step per env step: Gymnasium's update is one Euler step of tau.
      world_(std::make_unique<BulletWorld>(kGravity, kTau)),
      body_(AddCartPole(*world_)) {}

CartPoleEnv::~CartPoleEnv() = default;

CartPoleState CartPoleEnv::state() const {
  if (physics_ == CartPolePhysics::kGymnasium) return gymnasium_state_;
  return {body_->getJointPos(kCart), body_->getJointVel(kCart), body_->getJointPos(kPole),
          body_->getJointVel(kPole)};
}

void CartPoleEnv::set_state(const CartPoleState& s) {
  gymnasium_state_ = s;
  body_->setJointPos(kCart, s.x);
  body_->setJointVel(kCart, s.x_dot);
  body_->setJointPos(kPole, s.theta);
  body_->setJointVel(kPole, s.theta_dot);
}

absl::Status CartPoleEnv::CheckResetOptions(const Kwargs& options) const {
  if (options.GetDouble("low") <= options.GetDouble("high")) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(kId, ": reset option low (", options.GetDouble("low"),
                   ") must not exceed high (", options.GetDouble("high"), ")"));
}

ResetResult CartPoleEnv::StartEpisode(const Kwargs& options) {
  const double low = options.GetDouble("low");
  const double high = options.GetDouble("high");
  // Four draws in Gymnasium's order (numpy's uniform of size 4).
  CartPoleState s;
  s.x = rng().Uniform(low, high);
  s.x_dot = rng().Uniform(low, high);
  s.theta = rng().Uniform(low, high);
  s.theta_dot = rng().Uniform(low, high);
  set_state(s);
  terminated_ = false;
  return ResetResult{Observation(s), {}};
}

absl::StatusOr<StepResult> CartPoleEnv::Step(const Tensor& action) {
  const double force =
      continuous_ ? kForce * action.AsDouble(0) : (action.AsInt64(0) == 1 ? kForce : -kForce);
  CartPoleState after;
  if (physics_ == CartPolePhysics::kGymnasium) {
    gymnasium_state_ = GymnasiumCartPoleStep(gymnasium_state_, force, integrator_);
    after = gymnasium_state_;
  } else {
    after = BulletStep(state(), force);
  }

  const bool terminated = after.x < -kXThreshold || after.x > kXThreshold ||
                          after.theta < -kThetaThreshold || after.theta > kThetaThreshold;
  double reward;
  if (!terminated) {
    reward = sutton_barto_reward_ ? 0.0 : 1.0;
  } else if (!terminated_) {
    terminated_ = true;  // The pole just fell.
    reward = sutton_barto_reward_ ? -1.0 : 1.0;
  } else {
    reward = sutton_barto_reward_ ? -1.0 : 0.0;
  }
  return StepResult{Observation(after), reward, terminated, false, {}};
}

CartPoleState CartPoleEnv::BulletStep(const CartPoleState& before, double force) {
  body_->clearForcesAndTorques();
  body_->addJointTorque(kCart, force);
  // Bullet's step: the accelerations at `before`, velocities v + tau * a, then positions
  // advanced with the new velocities (semi-implicit Euler).
  world_->Step(kTau);
  CartPoleState after = state();
  if (integrator_ == CartPoleIntegrator::kEuler) {
    // Gymnasium's explicit Euler keeps Bullet's velocities (its x_dot + tau * xacc) but
    // advances the positions with the velocities from before the step.
    after.x = before.x + kTau * before.x_dot;
    after.theta = before.theta + kTau * before.theta_dot;
    body_->setJointPos(kCart, after.x);
    body_->setJointPos(kPole, after.theta);
  }
  return after;
}

absl::StatusOr<RenderFrame> CartPoleEnv::Render() { return RenderFrame(RenderCartPole(state())); }

EnvSpec CartPoleSpec() {
  return EnvSpec{
      .id = kId,
      .description =
          "Gymnasium's cart-pole on Bullet: keep a pole hinged on a cart upright by pushing the "
          "cart left or right. Box(4) float32 observations [cart position, cart velocity, pole "
          "angle, pole angular velocity]; Discrete(2) actions push left/right with 10 N (or a "
          "continuous Box(1) force fraction). +1 per step; terminated when |x| > 2.4 or the "
          "pole tilts past 12 degrees; 500 steps at most. Trajectories follow Gymnasium's "
          "equations for either of its integrators; with physics \"gymnasium\" they equal "
          "Gymnasium's bit for bit.",
      .max_episode_steps = 500,
      .reward_threshold = 475.0,
      .render_modes = {"rgb_array"},
      .render_fps = 50.0,  // 1 / tau, Gymnasium's.
      .kwargs = {{.name = "kinematics_integrator",
                  .type = KwargType::kString,
                  .default_value = Value("euler"),
                  .description = "Gymnasium's integrator: \"euler\" (positions advance with the "
                                 "velocities before the step) or \"semi-implicit euler\" "
                                 "(velocities first, then positions with them)",
                  .choices = {"euler", "semi-implicit euler"}},
                 {.name = "continuous",
                  .type = KwargType::kBool,
                  .default_value = Value(false),
                  .description = "actions are Box(-1, 1, (1,)) and push with 10 N times the action "
                                 "instead of Discrete(2)"},
                 {.name = "sutton_barto_reward",
                  .type = KwargType::kBool,
                  .default_value = Value(false),
                  .description = "Gymnasium 1.0's option: reward 0 per step and -1 on the "
                                 "terminating step, instead of +1 per step"},
                 {.name = "physics",
                  .type = KwargType::kString,
                  .default_value = Value("bullet"),
                  .description = "what steps the cart and pole: \"bullet\" (Bullet's multibody) "
                                 "or \"gymnasium\" (Gymnasium's own equations in its order of "
                                 "operations, float64: trajectories equal Gymnasium's bit for bit)",
                  .choices = {"bullet", "gymnasium"}}},
      // Gymnasium's maybe_parse_reset_bounds.
      .reset_options = {{.name = "low",
                         .type = KwargType::kDouble,
                         .default_value = Value(kDefaultLow),
                         .description = "lower bound of the four uniform start values; at most "
                                        "high"},
                        {.name = "high",
                         .type = KwargType::kDouble,
                         .default_value = Value(kDefaultHigh),
                         .description = "upper bound of the four uniform start values"}},
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakeCartPole(const Kwargs& kwargs) {
  const CartPoleIntegrator integrator = kwargs.GetString("kinematics_integrator") == "euler"
                                            ? CartPoleIntegrator::kEuler
                                            : CartPoleIntegrator::kSemiImplicitEuler;
  return std::make_unique<CartPoleEnv>(
      integrator, kwargs.GetBool("continuous"), kwargs.GetBool("sutton_barto_reward"),
      kwargs.GetString("physics") == "gymnasium" ? CartPolePhysics::kGymnasium
                                                 : CartPolePhysics::kBullet);
}

}  // namespace gymrpc::envs
