#include "flocs/floc_modules.hpp"

namespace afloc::flocs {

FlocModules make_floc_modules(const CoalescenceParameters* coalescence,
                              const FragmentationParameters* fragmentation) {
  FlocModules m;
  m.state = std::make_shared<FlocState>();
  if (coalescence) m.coalescence = coalescence_registry().at(coalescence->criterion)(*coalescence, m.state);
  if (fragmentation) {
    m.fragmentation = fragmentation_registry().at(fragmentation->criterion)(*fragmentation, m.state);
  }
  return m;
}

}  // namespace afloc::flocs
