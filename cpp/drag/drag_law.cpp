#include "drag/drag_law.hpp"

#include <cmath>
#include <cstring>
#include <span>

#include "core/error.hpp"
#include "dem/parallel.hpp"
#include "drag/reynolds_power_cache.hpp"

namespace afloc::drag {
namespace {

// One loop over the primaries per step; the correlation is a template argument so that the
// per-primary work is inlined (no virtual call per particle).
struct Gidaspow {
  template <class P>
  Real operator()(const FluidProperties& f, Real e, Real d, Real s, P&& p) const {
    return gidaspow_drag(f, e, d, s, p);
  }
};
struct GidaspowBlend {
  template <class P>
  Real operator()(const FluidProperties& f, Real e, Real d, Real s, P&& p) const {
    return blended_gidaspow_drag(f, e, d, s, p);
  }
};
struct Stokes {
  template <class P>
  Real operator()(const FluidProperties& f, Real e, Real d, Real s, P&& p) const {
    return stokes_drag(f, e, d, s, p);
  }
};

template <class Correlation>
class CorrelationDrag final : public dem::DragLaw {
 public:
  CorrelationDrag(std::string name, const FluidProperties& f) : name_(std::move(name)), fluid_(f) {}
  [[nodiscard]] std::string name() const override { return name_; }

  [[nodiscard]] std::string checkpoint_state() const override {
    std::vector<Real> s = cache_.state();
    const std::vector<Real> v = voidage_cache_.state();
    s.insert(s.end(), v.begin(), v.end());
    return std::string(reinterpret_cast<const char*>(s.data()), s.size() * sizeof(Real));
  }
  void restore_state(const std::string& bytes) override {
    std::vector<Real> s(bytes.size() / sizeof(Real));
    std::memcpy(s.data(), bytes.data(), s.size() * sizeof(Real));
    const auto half = static_cast<std::ptrdiff_t>(s.size() / 2);
    cache_.set_state(std::vector<Real>(s.begin(), s.begin() + half));
    voidage_cache_.set_state(std::vector<Real>(s.begin() + half, s.end()));
  }

  void renumber(const dem::Renumbering& r) override {
    cache_.renumber(r);
    voidage_cache_.renumber(r);
  }

  void apply(dem::PrimaryStore& p, const dem::BodyStore& b) override {
    apply_over(p, b, AllPrimaries{p.size()});
  }
  void apply_primaries(dem::PrimaryStore& p, const dem::BodyStore& b,
                       std::span<const dem::Index> primaries) override {
    apply_over(p, b, ListedPrimaries{primaries});
  }
  [[nodiscard]] bool applies_ranges() const override { return true; }
  void prepare_ranges(const dem::PrimaryStore& p) override { size_caches(p); }
  void apply_range(dem::PrimaryStore& p, const dem::BodyStore& b, dem::Index begin,
                   dem::Index end) override {
    apply_over(p, b, RangeOfPrimaries{begin, end});  // sized by prepare_ranges: no resize here
  }
  [[nodiscard]] bool has_scalar_coefficient() const override { return true; }
  void coefficients(const dem::PrimaryStore& p, std::span<const dem::Index> primaries,
                    const Real* slip, Real* c) override {
    size_caches(p);
    const FluidProperties fluid = fluid_;
    // per primary: its own coefficient and cache entry (threaded: dem/parallel.hpp)
    const auto n = static_cast<dem::Index>(primaries.size());
    dem::parallel::blocks(n, [&](dem::Index q0, dem::Index q1) {
      for (dem::Index q = q0; q < q1; ++q) {
        const dem::Index i = primaries[static_cast<std::size_t>(q)];
        const CachedPowers power{this, static_cast<std::size_t>(i)};
        c[i] = Correlation{}(fluid, p.porosity[i], 2 * p.radius_m[i], slip[i], power);
      }
    });
  }

 private:
  // The primaries a pass runs over: all of them (a plain counted loop that vectorises), or a
  // list (the multi-rate integrator's fine steps).
  struct AllPrimaries {
    dem::Index n;
    [[nodiscard]] dem::Index size() const { return n; }
    dem::Index operator[](dem::Index k) const { return k; }
  };
  struct RangeOfPrimaries {
    dem::Index begin, end;
    [[nodiscard]] dem::Index size() const { return end - begin; }
    dem::Index operator[](dem::Index k) const { return begin + k; }
  };
  struct ListedPrimaries {
    std::span<const dem::Index> list;
    [[nodiscard]] dem::Index size() const { return static_cast<dem::Index>(list.size()); }
    dem::Index operator[](dem::Index k) const { return list[static_cast<std::size_t>(k)]; }
  };

  void size_caches(const dem::PrimaryStore& p) {
    cache_.resize(static_cast<std::size_t>(p.size()));
    voidage_cache_.resize(static_cast<std::size_t>(p.size()));
  }

  template <class Primaries>
  void apply_over(dem::PrimaryStore& p, const dem::BodyStore& b, Primaries primaries) {
    size_caches(p);
    const FluidProperties fluid = fluid_;  // a local copy: the stores below cannot alias it
    const dem::Index* body = p.body.data();
    const Real* ufx = p.fluid_ux_m_per_s.data();
    const Real* ufy = p.fluid_uy_m_per_s.data();
    const Real* eps = p.porosity.data();
    const Real* radius = p.radius_m.data();
    const Real* rx = p.rx_m.data();
    const Real* ry = p.ry_m.data();
    const Real* vx = b.vx_pred_m_per_s.data();
    const Real* vy = b.vy_pred_m_per_s.data();
    const Real* wz = b.omega_pred_rad_per_s.data();
    Real* __restrict dx = p.drag_x_N.data();
    Real* __restrict dy = p.drag_y_N.data();
    // per primary: its own drag and cache entry (threaded: dem/parallel.hpp)
    dem::parallel::blocks(primaries.size(), [=, this](dem::Index q0, dem::Index q1) {
      for (dem::Index q = q0; q < q1; ++q) {
        const dem::Index i = primaries[q];
        // slip against the predicted end-of-step velocity (second order, see DemSystem::step)
        const dem::Index k = body[i];
        const Real ux = ufx[i] - (vx[k] - wz[k] * ry[i]);
        const Real uy = ufy[i] - (vy[k] + wz[k] * rx[i]);
        const Real slip = std::sqrt(ux * ux + uy * uy);
        const CachedPowers power{this, static_cast<std::size_t>(i)};
        const Real c = Correlation{}(fluid, eps[i], 2 * radius[i], slip, power);
        dx[i] = c * ux;
        dy[i] = c * uy;
      }
    });
  }

  // Re^0.687 and eps^-2.65 of one primary through the caches (exact to round-off).
  struct CachedPowers {
    CorrelationDrag* self;
    std::size_t i;
    Real operator()(Real re) const { return self->cache_.power(i, re); }
    Real voidage(Real eps) const { return self->voidage_cache_.power_relative(i, eps); }
  };

  std::string name_;
  FluidProperties fluid_;
  ReynoldsPowerCache cache_;
  ReynoldsPowerCache voidage_cache_{Real(-2.65)};
};

}  // namespace

const Registry<DragFactory>& drag_law_registry() {
  static const Registry<DragFactory> r(
      "drag law",
      {{"gidaspow", +[](const FluidProperties& f) -> std::unique_ptr<dem::DragLaw> {
          return std::make_unique<CorrelationDrag<Gidaspow>>("gidaspow", f);
        }},
       {"gidaspow_blend", +[](const FluidProperties& f) -> std::unique_ptr<dem::DragLaw> {
          return std::make_unique<CorrelationDrag<GidaspowBlend>>("gidaspow_blend", f);
        }},
       {"stokes", +[](const FluidProperties& f) -> std::unique_ptr<dem::DragLaw> {
          return std::make_unique<CorrelationDrag<Stokes>>("stokes", f);
        }},
       {"none", +[](const FluidProperties& /*f*/) -> std::unique_ptr<dem::DragLaw> { return nullptr; }}});
  return r;
}

std::unique_ptr<dem::DragLaw> make_drag_law(const std::string& name, const FluidProperties& f) {
  return drag_law_registry().at(name)(f);
}

}  // namespace afloc::drag
