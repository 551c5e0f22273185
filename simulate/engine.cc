#include <bipedgen/simulate/engine.h>

#include <fmt/format.h>

#include <cstring>
#include <mutex>
#include <vector>

#include <bipedgen/simulate/mjcf.h>

namespace bipedgen::simulate {
namespace {

// MuJoCo's default handlers print, write MUJOCO_LOG.TXT and exit(): library
// code must do none of that. Warnings are also counted in mjData::warning,
// which the simulation reads; the text is dropped.
void ThrowError(const char* msg) { throw EngineError(std::string("MuJoCo: ") + msg); }
void IgnoreWarning(const char*) {}

void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowError;
    mju_user_warning = IgnoreWarning;
  });
}

int Id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw EngineError(fmt::format("the MuJoCo model has no element named \"{}\"", name));
  return id;
}

}  // namespace

Engine::Engine(const model::RobotModel& robot, const std::string& mjcf) {
  InstallHandlers();
  static constexpr const char* kFile = "bipedgen.xml";
  // mjVFS holds 2,000 file names of 1,000 bytes: on the heap, not the stack;
  // its file buffers are freed by mj_deleteVFS, also when MuJoCo throws.
  struct Vfs {
    mjVFS v;
    Vfs() { mj_defaultVFS(&v); }
    ~Vfs() { mj_deleteVFS(&v); }
  };
  const auto vfs = std::make_unique<Vfs>();
  if (mj_makeEmptyFileVFS(&vfs->v, kFile, static_cast<int>(mjcf.size())) != 0)
    throw EngineError("MuJoCo: cannot make the in-memory model file");
  std::memcpy(vfs->v.filedata[vfs->v.nfile - 1], mjcf.data(), mjcf.size());
  char error[1000] = "";
  m_.reset(mj_loadXML(kFile, &vfs->v, error, sizeof error));
  if (!m_) throw EngineError(std::string("MuJoCo refused the model: ") + error);
  d_.reset(mj_makeData(m_.get()));
  if (!d_) throw EngineError("MuJoCo: cannot allocate the simulation data");

  const mjModel* m = m_.get();
  const int base = Id(m, mjOBJ_JOINT, kBaseJointName);
  base_qpos_ = m->jnt_qposadr[base];
  base_dof_ = m->jnt_dofadr[base];
  trunk_ = Id(m, mjOBJ_BODY, robot.body.link);
  for (const model::LegModel& leg : robot.legs) {
    for (int r = 0; r < model::kJointsPerLeg; ++r) {
      const int q = runtime::JointIndex(leg.side, static_cast<model::JointRole>(r));
      const int j = Id(m, mjOBJ_JOINT, leg.joints[r].name);
      qpos_[q] = m->jnt_qposadr[j];
      dof_[q] = m->jnt_dofadr[j];
      actuator_[q] = Id(m, mjOBJ_ACTUATOR, leg.joints[r].name);
    }
    Foot& f = feet_[static_cast<int>(leg.side)];
    f.body = Id(m, mjOBJ_BODY, leg.foot.link);
    f.sole_body = Id(m, mjOBJ_BODY, SoleBodyName(leg.side));
    f.sole_geom = Id(m, mjOBJ_GEOM, SoleGeomName(leg.side));
    f.f_site = Id(m, mjOBJ_SITE, FSiteName(leg.side));
    f.s_site = Id(m, mjOBJ_SITE, SSiteName(leg.side));
    const int spring = Id(m, mjOBJ_JOINT, SpringJointName(leg.side));
    f.spring_qpos = m->jnt_qposadr[spring];
    f.spring_dof = m->jnt_dofadr[spring];
  }
}

}  // namespace bipedgen::simulate
