#include "flocs/floc_modules.hpp"

namespace afloc::flocs {

FlocModules make_floc_modules(const CoalescenceParameters* coalescence,
                              const FragmentationParameters* fragmentation) {
  FlocModules m;
  m.state = std::make_shared<FlocState>();
  if (coalescence) m.coalescence = std::make_unique<CoalescenceEnergyBarrier>(*coalescence, m.state);
  if (fragmentation) {
    m.fragmentation = std::make_unique<FragmentationBondStrength>(*fragmentation, m.state);
  }
  return m;
}

}  // namespace afloc::flocs
