#include "drag/drag_law.hpp"

#include <cmath>

#include "core/error.hpp"

namespace afloc::drag {
namespace {

// One loop over the primaries per step; the correlation is a template argument so that the
// per-primary work is inlined (no virtual call per particle).
template <Real (*Coefficient)(const FluidProperties&, Real, Real, Real)>
class CorrelationDrag final : public dem::DragLaw {
 public:
  CorrelationDrag(std::string name, const FluidProperties& f) : name_(std::move(name)), fluid_(f) {}
  [[nodiscard]] std::string name() const override { return name_; }

  void apply(dem::PrimaryStore& p, const dem::BodyStore& b) override {
    const dem::Index n = p.size();
    for (dem::Index i = 0; i < n; ++i) {
      const dem::Index k = p.body[i];
      // slip against the predicted end-of-step velocity (second order, see DemSystem::step)
      const Real w = b.omega_pred_rad_per_s[k];
      const Real ux = p.fluid_ux_m_per_s[i] - (b.vx_pred_m_per_s[k] - w * p.ry_m[i]);
      const Real uy = p.fluid_uy_m_per_s[i] - (b.vy_pred_m_per_s[k] + w * p.rx_m[i]);
      const Real slip = std::sqrt(ux * ux + uy * uy);
      const Real r = p.radius_m[i];
      const Real volume = Real(4) / 3 * kPi * r * r * r;
      const Real c = volume * Coefficient(fluid_, p.porosity[i], 2 * r, slip);
      p.drag_x_N[i] = c * ux;
      p.drag_y_N[i] = c * uy;
    }
  }

 private:
  std::string name_;
  FluidProperties fluid_;
};

}  // namespace

const std::vector<std::string>& drag_law_names() {
  static const std::vector<std::string> names{"gidaspow", "gidaspow_blend", "stokes", "none"};
  return names;
}

std::unique_ptr<dem::DragLaw> make_drag_law(const std::string& name, const FluidProperties& f) {
  if (name == "gidaspow") return std::make_unique<CorrelationDrag<gidaspow_coefficient>>(name, f);
  if (name == "gidaspow_blend") {
    return std::make_unique<CorrelationDrag<blended_gidaspow_coefficient>>(name, f);
  }
  if (name == "stokes") return std::make_unique<CorrelationDrag<stokes_coefficient>>(name, f);
  if (name == "none") return nullptr;
  throw InputError("unknown drag law '" + name + "'");
}

}  // namespace afloc::drag
