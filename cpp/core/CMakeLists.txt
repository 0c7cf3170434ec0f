add_library(afloc_core INTERFACE)
target_include_directories(afloc_core INTERFACE ${PROJECT_SOURCE_DIR}/cpp)
target_link_libraries(afloc_core INTERFACE Eigen3::Eigen)
