# Reference models: closed forms (Eq 18, Eq 20, Smoluchowski, breakage), conservation, kernels,
# error paths.
afloc_add_gtest(test_reference_unit LABEL unit
  SOURCES test_cvode_integrator.cpp test_population_balance_unit.cpp test_kernels_unit.cpp
          test_eigen_dense_linear_solver.cpp
  LIBS afloc_reference SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunmatrixdense_shared)
afloc_add_gtest(test_reference_verification LABEL verification
  SOURCES test_chimmili_closed_form.cpp test_smoluchowski_closed_form.cpp
          test_population_balance_closed_forms.cpp
  LIBS afloc_reference)
