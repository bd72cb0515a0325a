#include "envs/physics/pendulum.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "envs/physics/bullet_world.h"
#include "envs/render/canvas.h"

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

// Gymnasium's frame: 500x500 pixels showing [-2.2, 2.2] m on both axes; a rod 1 m long and
// 0.2 m wide with round ends, and a 0.05 m axle.
constexpr int kScreen = 500;
constexpr double kBound = 2.2;
constexpr double kRodWidth = 0.2;
constexpr double kAxleRadius = 0.05;
constexpr Color kRodColor{204, 77, 77};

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

// Gymnasium's reset options: the half-widths x_init (theta) and y_init (theta'), refusing
// unknown options as well.
absl::StatusOr<std::pair<double, double>> ParseResetOptions(const Struct& options) {
  double x_init = kDefaultXInit;
  double y_init = kDefaultYInit;
  for (const auto& [name, value] : options) {
    if (name != "x_init" && name != "y_init") {
      return absl::InvalidArgumentError(absl::StrCat(kId, ": unknown reset option '", name,
                                                     "'; accepted options: x_init, y_init"));
    }
    if (!value.is_number() || !std::isfinite(value.number_value())) {
      return absl::InvalidArgumentError(absl::StrCat(
          kId, ": reset option '", name, "' must be a finite number, got ", value.DebugString()));
    }
    (name == "x_init" ? x_init : y_init) = value.number_value();
  }
  return std::pair{x_init, y_init};
}

Tensor Observation(const PendulumState& s) {
  return Tensor(
      DType::kFloat32, {3},
      std::vector<float>{static_cast<float>(std::cos(s.theta)),
                         static_cast<float>(std::sin(s.theta)), static_cast<float>(s.theta_dot)});
}

// An arc of `radius` pixels round `centre` over three quarters of a turn, with an arrow head at
// its end: counter-clockwise on screen for a positive torque.
void DrawTorqueArrow(Canvas& canvas, Point centre, double radius, bool counter_clockwise) {
  constexpr int kSegments = 24;
  constexpr double kSpan = 1.5 * std::numbers::pi;
  const double thickness = std::max(1.0, radius / 8);
  std::vector<Point> arc;
  for (int i = 0; i <= kSegments; ++i) {
    const double angle = (counter_clockwise ? 1 : -1) * kSpan * i / kSegments;
    // Screen y points down, so a counter-clockwise turn decreases y at first.
    arc.push_back({centre.x + radius * std::cos(angle), centre.y - radius * std::sin(angle)});
  }
  for (int i = 0; i + 2 < static_cast<int>(arc.size()); ++i) {
    canvas.DrawLine(arc[i], arc[i + 1], thickness, Color{0, 0, 0});
  }
  canvas.DrawArrow(arc[arc.size() - 2], arc.back(), thickness, 3 * thickness, Color{0, 0, 0});
}

}  // namespace

double PendulumAngleNormalize(double x) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  // numpy's remainder: fmod, moved into [0, 2 pi) when the signs differ.
  double mod = std::fmod(x + std::numbers::pi, kTwoPi);
  if (mod < 0.0) mod += kTwoPi;
  return mod - std::numbers::pi;
}

PendulumEnv::PendulumEnv(double g, std::string render_mode)
    : EnvBase(std::move(render_mode)),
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
  has_state_ = true;
}

absl::StatusOr<ResetResult> PendulumEnv::Reset(std::optional<uint64_t> seed,
                                               const Struct& options) {
  absl::StatusOr<std::pair<double, double>> high = ParseResetOptions(options);
  if (!high.ok()) return high.status();
  SeedIfGiven(seed);
  const auto [x_init, y_init] = *high;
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
  if (render_mode() != "rgb_array") {
    return absl::FailedPreconditionError(
        absl::StrCat(kId, ": render() needs render_mode \"rgb_array\" at make time"));
  }
  if (!has_state_) {
    return absl::FailedPreconditionError(
        absl::StrCat(kId, ": render() before reset(): there is no state to draw"));
  }
  const PendulumState s = state();
  Canvas canvas(kScreen, kScreen, Color{255, 255, 255});
  const Viewport view(-kBound, -kBound, kBound, kBound, kScreen, kScreen);
  const Point pivot = view.ToPixels(0, 0);
  const Point tip = view.ToPixels(-std::sin(s.theta), std::cos(s.theta));
  // Gymnasium's rod is a rectangle from the pivot to the tip, plus a disc at each end.
  const double half_width = view.Scale(kRodWidth) / 2;
  const double dx = tip.x - pivot.x;
  const double dy = tip.y - pivot.y;
  const double norm = std::hypot(dx, dy);
  const double nx = -dy / norm * half_width;
  const double ny = dx / norm * half_width;
  canvas.FillPolygon({{pivot.x + nx, pivot.y + ny},
                      {tip.x + nx, tip.y + ny},
                      {tip.x - nx, tip.y - ny},
                      {pivot.x - nx, pivot.y - ny}},
                     kRodColor);
  canvas.FillCircle(pivot, half_width, kRodColor);
  canvas.FillCircle(tip, half_width, kRodColor);
  if (last_u_.has_value() && *last_u_ != 0.0) {
    // Gymnasium's arrow image is scale * |u| / 2 pixels square.
    DrawTorqueArrow(canvas, pivot, view.Scale(std::abs(*last_u_)) * 0.2, *last_u_ > 0);
  }
  canvas.FillCircle(pivot, view.Scale(kAxleRadius), Color{0, 0, 0});
  return RenderFrame(canvas.ToTensor());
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
      .kwargs =
          {
              {.name = "g",
               .type = KwargType::kDouble,
               .default_value = Value(10.0),
               .description = "gravity in m/s^2 (Gymnasium's g)",
               .min = 0.0,
               .max = 1000.0},
          },
  };
}

absl::StatusOr<std::unique_ptr<Env>> MakePendulum(const Kwargs& kwargs,
                                                  const std::string& render_mode) {
  if (!render_mode.empty() && render_mode != "rgb_array") {
    return absl::InvalidArgumentError(absl::StrCat(
        kId, ": render_mode must be \"rgb_array\" or none, got \"", render_mode, "\""));
  }
  std::unique_ptr<Env> env = std::make_unique<PendulumEnv>(kwargs.GetDouble("g"), render_mode);
  return env;
}

}  // namespace gymrpc::envs
