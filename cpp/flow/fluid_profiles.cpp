#include "flow/fluid_profiles.hpp"

#include <span>

#include "core/error.hpp"

namespace afloc::flow {
namespace {

// u(y) as a functor so that the sampling loop is inlined for each profile.
template <class Profile>
class ProfileFlow final : public dem::FluidSampler {
 public:
  ProfileFlow(std::string name, Profile profile) : name_(std::move(name)), profile_(profile) {}
  [[nodiscard]] std::string name() const override { return name_; }
  void sample(dem::PrimaryStore& p, Real /*time_s*/) override {
    const dem::Index n = p.size();
    for (dem::Index i = 0; i < n; ++i) p.fluid_ux_m_per_s[i] = profile_.u(p.y_m[i]);
    // fluid_uy stays 0 and porosity stays 1: set once when the arrays were sized.
    // Rotation rate of u(y): half the vorticity, -du/dy / 2.
    if (rotation_wanted_) {
      for (dem::Index i = 0; i < n; ++i) p.fluid_rotation_rad_per_s[i] = Real(-0.5) * profile_.dudy(p.y_m[i]);
    }
  }
  void sample_primaries(dem::PrimaryStore& p, std::span<const dem::Index> primaries,
                        Real /*time_s*/) override {
    for (const dem::Index i : primaries) p.fluid_ux_m_per_s[i] = profile_.u(p.y_m[i]);
    if (rotation_wanted_) {
      for (const dem::Index i : primaries) {
        p.fluid_rotation_rad_per_s[i] = Real(-0.5) * profile_.dudy(p.y_m[i]);
      }
    }
  }
  // u(y) of each primary alone: safe on disjoint ranges from several threads (dem/parallel.hpp)
  [[nodiscard]] bool samples_ranges() const override { return true; }
  void sample_range(dem::PrimaryStore& p, dem::Index begin, dem::Index end, Real /*time_s*/) override {
    for (dem::Index i = begin; i < end; ++i) p.fluid_ux_m_per_s[i] = profile_.u(p.y_m[i]);
    if (rotation_wanted_) {
      for (dem::Index i = begin; i < end; ++i) p.fluid_rotation_rad_per_s[i] = Real(-0.5) * profile_.dudy(p.y_m[i]);
    }
  }
  [[nodiscard]] Real velocity_at(Real /*x_m*/, Real y_m) const override { return profile_.u(y_m); }
  [[nodiscard]] Real shear_rate_at(Real /*x_m*/, Real y_m) const override {
    return profile_.dudy(y_m);
  }

 private:
  std::string name_;
  Profile profile_;
};

struct Still {
  [[nodiscard]] Real u(Real) const { return 0; }
  [[nodiscard]] Real dudy(Real) const { return 0; }
};
struct UniformShear {
  Real gamma;
  [[nodiscard]] Real u(Real y) const { return gamma * y; }
  [[nodiscard]] Real dudy(Real) const { return gamma; }
};
struct HalfChannel {
  Real u_max, width;  // u_max = 1.5 U
  [[nodiscard]] Real u(Real y) const {
    const Real s = (width - y) / width;
    return u_max * (1 - s * s);
  }
  [[nodiscard]] Real dudy(Real y) const { return 2 * u_max * (width - y) / (width * width); }
};

}  // namespace

const Registry<PrescribedFlow>& prescribed_flow_registry() {
  static const Registry<PrescribedFlow> r(
      "prescribed flow",
      {{"half_channel", {+[](const ProfileParameters& q) -> std::unique_ptr<dem::FluidSampler> {
                           return std::make_unique<ProfileFlow<HalfChannel>>(
                               "half_channel", HalfChannel{Real(1.5) * q.bulk_velocity_m_per_s, q.width_m});
                         },
                         true}},
       {"uniform_shear", {+[](const ProfileParameters& q) -> std::unique_ptr<dem::FluidSampler> {
                            return std::make_unique<ProfileFlow<UniformShear>>("uniform_shear",
                                                                               UniformShear{q.shear_rate_1_per_s});
                          },
                          false}},
       {"still", {+[](const ProfileParameters& /*q*/) -> std::unique_ptr<dem::FluidSampler> {
                    return std::make_unique<ProfileFlow<Still>>("still", Still{});
                  },
                  false}}});
  return r;
}

std::unique_ptr<dem::FluidSampler> make_prescribed_flow(const std::string& name, const ProfileParameters& q) {
  return prescribed_flow_registry().at(name).make(q);
}

}  // namespace afloc::flow
