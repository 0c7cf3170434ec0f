# Unit tests of afloc_io: namelist syntax, schema errors, resolved-case round trip, writers, run folder.
afloc_add_gtest(test_io LABEL unit
  SOURCES
    test_namelist.cpp
    test_case_schema.cpp
    test_csv.cpp
    test_vtk.cpp
    test_atomic_file.cpp
    test_run_folder.cpp
    test_progress.cpp
    test_input_limits.cpp
  LIBS afloc_io)
