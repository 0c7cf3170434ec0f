// Prints the work-precision tables of the reference models (until the driver's
// `asphaltene-floc verify reference` calls run_reference_verification directly).
// Usage: afloc_reference_verify [OUTPUT_DIR]
#include <iostream>
#include <string>

#include "core/error.hpp"
#include "reference/work_precision.hpp"

int main(int argc, char** argv) {
  try {
    return afloc::reference::run_reference_verification(std::cout, argc > 1 ? argv[1] : "");
  } catch (const afloc::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
