# Analysis: Eq 21-23, distribution fits, Chimmili fits, the compare report and the sweep,
# on synthetic run folders the tests write (docs/architecture.md, "Run folder contract").
afloc_add_gtest(test_analysis_unit LABEL unit
  SOURCES test_run_folder.cpp test_distribution_fit.cpp test_fractal_dimension.cpp test_collision_rates.cpp
  LIBS afloc_analysis)
afloc_add_gtest(test_analysis_verification LABEL verification
  SOURCES test_chimmili_fit.cpp
  LIBS afloc_analysis)
afloc_add_gtest(test_analysis_measured LABEL unit
  SOURCES test_measured_kernels.cpp
  LIBS afloc_analysis afloc_flocs)
afloc_add_gtest(test_analysis_event_log_run LABEL verification
  SOURCES test_event_log_run.cpp
  LIBS afloc_analysis afloc_app)
afloc_add_gtest(test_analysis_report LABEL unit
  SOURCES test_compare_report.cpp
  LIBS afloc_analysis)
afloc_add_gtest(test_analysis_equilibrium LABEL verification
  SOURCES test_equilibrium.cpp
  LIBS afloc_analysis)
