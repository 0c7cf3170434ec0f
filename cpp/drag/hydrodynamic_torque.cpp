#include "drag/hydrodynamic_torque.hpp"

#include "core/constants.hpp"

namespace afloc::drag {
namespace {

// T = 8 pi mu R^3 (Omega - omega): the torque on a sphere in a fluid rotating at Omega.
class StokesRotlet final : public dem::HydrodynamicTorque {
 public:
  explicit StokesRotlet(Real viscosity_Pa_s) : viscosity_Pa_s_(viscosity_Pa_s) {}
  [[nodiscard]] std::string name() const override { return "stokes_rotlet"; }
  [[nodiscard]] Real resistance_N_m_s(Real radius_m) const override {
    return 8 * kPi * viscosity_Pa_s_ * radius_m * radius_m * radius_m;
  }

 private:
  Real viscosity_Pa_s_;
};

}  // namespace

const Registry<HydrodynamicTorqueFactory>& hydrodynamic_torque_registry() {
  static const Registry<HydrodynamicTorqueFactory> r(
      "hydrodynamic torque",
      {{"none", +[](const FluidProperties& /*f*/) -> std::unique_ptr<dem::HydrodynamicTorque> {
          return nullptr;
        }},
       {"stokes_rotlet", +[](const FluidProperties& f) -> std::unique_ptr<dem::HydrodynamicTorque> {
          return std::make_unique<StokesRotlet>(f.viscosity_Pa_s);
        }}});
  return r;
}

std::unique_ptr<dem::HydrodynamicTorque> make_hydrodynamic_torque(const std::string& name,
                                                                  const FluidProperties& f) {
  return hydrodynamic_torque_registry().at(name)(f);
}

}  // namespace afloc::drag
