#pragma once
// Floc measures of section 3.1: floc count, mean primaries per floc (Eq 22), mean floc radius
// over R_p (Eq 21), and the particle size distribution (one floc per row).
//
// The paper does not define the floc radius R_Fi (physics notes item 6). Two definitions, both
// giving R_p for a singlet (docs/flocs.md "Floc radius"):
//   gyration         R_g = sqrt( sum_k m_k (|r_k - r_CG|^2 + R_k^2) / sum_k m_k )
//   equivalent_area  R_A = sqrt( sum_k R_k^2 )   (disc of the primaries' total projected area)
// Singlets count as flocs of one primary (physics notes item 9).
#include <iosfwd>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "dem/dem_system.hpp"

namespace afloc::flocs {

enum class FlocRadius { gyration, equivalent_area };

/// &output floc_radius: "gyration", "equivalent_area".
const Registry<FlocRadius>& floc_radius_registry();
/// floc_radius_registry().at(name): throws InputError for an unknown name.
FlocRadius parse_floc_radius(const std::string& name);
[[nodiscard]] std::string floc_radius_name(FlocRadius r);

struct FlocSize {
  dem::Index floc_id = dem::kNone;   ///< smallest id of its primaries (dem::body_labels)
  dem::Index primaries = 0;
  Real gyration_radius_m = 0;
  Real equivalent_area_radius_m = 0;
};

struct FlocMeasures {
  FlocRadius radius_definition = FlocRadius::gyration;
  Real primary_radius_m = 0;             ///< R_p: the number mean of the primaries' radii
  dem::Index floc_count = 0;             ///< N_F (singlets included)
  dem::Index primary_count = 0;
  Real mean_primaries_per_floc = 0;      ///< Eq 22: primaries / flocs
  Real mean_floc_radius_over_Rp = 0;     ///< Eq 21: number mean of R_Fi over flocs, / R_p
  std::vector<FlocSize> flocs;           ///< one per body

  /// R_Fi of one floc under the chosen definition, m.
  [[nodiscard]] Real radius_m(const FlocSize& f) const {
    return radius_definition == FlocRadius::gyration ? f.gyration_radius_m
                                                     : f.equivalent_area_radius_m;
  }
};

/// Measures every body of the DEM (cost O(primaries)).
FlocMeasures measure_flocs(const dem::DemSystem& dem, FlocRadius definition);

/// Writes one PSD snapshot in the run-folder format (docs/architecture.md): the line
/// "# time_s = T", then the header
/// floc_id,primaries,radius_m,radius_over_Rp,gyration_radius_m,equivalent_area_radius_m
/// and one floc per row, numbers in shortest round-trip form.
void write_psd_csv(std::ostream& out, Real time_s, const FlocMeasures& m);
/// The same into a file (created or truncated); throws InputError if it cannot be written.
void write_psd_file(const std::string& path, Real time_s, const FlocMeasures& m);

}  // namespace afloc::flocs
