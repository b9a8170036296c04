// MuJoCo-integrated two-link arm under the computed-torque servo (see mujoco_arm.hpp).
#include "kbc/plants/mujoco_arm.hpp"

#include <cmath>
#include <stdexcept>

#include <mujoco/mujoco.h>

namespace kbc {

struct MujocoArm::Model {
  explicit Model(mjModel* loaded) : m(loaded) {}
  ~Model() { mj_deleteModel(m); }
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  mjModel* m;
};

namespace {

// An mjData and the model it belongs to. mj_makeData allocates; mj_copyData into an existing mjData of the
// same model only copies, which is what assign needs.
class MujocoArmState final : public SubsystemState {
 public:
  explicit MujocoArmState(std::shared_ptr<const MujocoArm::Model> model)
      : model_(std::move(model)), data_(mj_makeData(model_->m)) {
    if (data_ == nullptr) throw std::runtime_error("mujoco arm: mj_makeData failed");
  }
  MujocoArmState(const MujocoArmState& other) : MujocoArmState(other.model_) { assign(other); }
  MujocoArmState& operator=(const MujocoArmState&) = delete;
  ~MujocoArmState() override { mj_deleteData(data_); }

  std::unique_ptr<SubsystemState> clone() const override { return std::make_unique<MujocoArmState>(*this); }
  void assign(const SubsystemState& other) override {
    mj_copyData(data_, model_->m, static_cast<const MujocoArmState&>(other).data_);
  }

  const mjModel* m() const { return model_->m; }
  mjData* d() const { return data_; }

 private:
  std::shared_ptr<const MujocoArm::Model> model_;
  mjData* data_;
};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("mujoco arm: " + what);
}

}  // namespace

MujocoArm::MujocoArm(const std::string& mjcf_path, ComputedTorqueServo servo, double sample_time,
                     const Eigen::Vector2d& initial_q)
    : servo_(servo), sample_time_(sample_time), timesteps_per_sample_(0), initial_q_(initial_q) {
  validate(servo_.model);
  char error[1000] = "";
  mjModel* loaded = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof error);
  if (loaded == nullptr) throw std::runtime_error("mujoco arm: cannot load " + mjcf_path + ": " + error);
  model_ = std::make_shared<const Model>(loaded);
  const mjModel* m = loaded;

  require(m->nq == 2 && m->nv == 2 && m->njnt == 2, mjcf_path + " must have exactly two joints");
  require(m->nu == 2, mjcf_path + " must have exactly two actuators");
  for (int j = 0; j < 2; ++j) {
    require(m->jnt_type[j] == mjJNT_HINGE, "joint " + std::to_string(j) + " must be a hinge");
    // The servo's τ goes straight into ctrl, so actuator j must apply exactly ctrl[j] to joint j.
    require(m->actuator_trntype[j] == mjTRN_JOINT && m->actuator_trnid[2 * j] == j,
            "actuator " + std::to_string(j) + " must drive joint " + std::to_string(j));
    require(m->actuator_gaintype[j] == mjGAIN_FIXED && m->actuator_gainprm[j * mjNGAIN] == 1.0 &&
                m->actuator_biastype[j] == mjBIAS_NONE && m->actuator_gear[6 * j] == 1.0 && !m->actuator_ctrllimited[j],
            "actuator " + std::to_string(j) + " must be a motor with gear 1 and no control limits");
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    joint_names_[static_cast<std::size_t>(j)] = name != nullptr ? name : "q" + std::to_string(j + 1);
  }
  require(std::isfinite(sample_time_) && sample_time_ > 0.0, "sample time must be > 0");
  const double ratio = sample_time_ / m->opt.timestep;
  timesteps_per_sample_ = static_cast<int>(std::lround(ratio));
  require(timesteps_per_sample_ >= 1 && std::abs(ratio - timesteps_per_sample_) < 1e-9 * ratio,
          "sample time must be a whole number of MJCF timesteps");
  require(initial_q_.allFinite(), "initial q must be finite");
}

MujocoArm::~MujocoArm() = default;

double MujocoArm::timestep() const { return model_->m->opt.timestep; }

std::string MujocoArm::axis_name(int axis) const { return joint_names_[axis == 0 ? 0 : 1]; }

std::unique_ptr<SubsystemState> MujocoArm::make_state() const {
  auto state = std::make_unique<MujocoArmState>(model_);
  mjData* d = state->d();
  d->qpos[0] = initial_q_[0];
  d->qpos[1] = initial_q_[1];
  return state;  // mj_makeData already zeroed qvel, ctrl and time
}

void MujocoArm::output(const SubsystemState& state, double* outputs) const {
  const mjData* d = static_cast<const MujocoArmState&>(state).d();
  outputs[0] = d->qpos[0];
  outputs[1] = d->qpos[1];
}

void MujocoArm::step(SubsystemState& state, const double* references) const {
  auto& s = static_cast<MujocoArmState&>(state);
  mjData* d = s.d();
  const Eigen::Vector2d torque =
      computed_torque(servo_, Eigen::Vector2d(references[0], references[1]), Eigen::Vector2d(d->qpos[0], d->qpos[1]),
                      Eigen::Vector2d(d->qvel[0], d->qvel[1]));
  d->ctrl[0] = torque[0];
  d->ctrl[1] = torque[1];
  for (int i = 0; i < timesteps_per_sample_; ++i) mj_step(s.m(), d);  // ctrl is held across mj_step
}

MujocoArm::Dynamics MujocoArm::dynamics(SubsystemState& scratch, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& qd) const {
  auto& s = static_cast<MujocoArmState&>(scratch);
  mjData* d = s.d();
  d->qpos[0] = q[0];
  d->qpos[1] = q[1];
  d->qvel[0] = qd[0];
  d->qvel[1] = qd[1];
  mj_forward(s.m(), d);
  mjtNum full[4];
  mj_fullM(s.m(), full, d->qM);  // qM is sparse; row-major dense 2x2
  Dynamics result;
  result.inertia << full[0], full[1], full[2], full[3];
  result.bias << d->qfrc_bias[0], d->qfrc_bias[1];
  return result;
}

}  // namespace kbc
