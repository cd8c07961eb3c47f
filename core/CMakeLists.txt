# hrik_core: model, kinematics, closed forms. Header templates (usable with
# ceres::Jet) plus a few compiled helpers. No I/O, no threads, no allocation
# after the model is built.
add_library(hrik_core
  src/model.cpp
  src/srs_geometry.cpp
  src/srs_analysis.cpp
  src/validity.cpp
  src/arm_ik.cpp
  src/arm_rates.cpp
  src/whole_body_solver.cpp
  src/whole_body_jacobian.cpp
  src/solver.cpp
  src/nonlinear_problem.cpp
  src/nonlinear_solver.cpp
)
target_include_directories(hrik_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Ceres REQUIRED)  # header-only parts: TinySolver and Jets
target_link_libraries(hrik_core PUBLIC Eigen3::Eigen Ceres::ceres)

# hrik_loader: start-up only. Reads a URDF plus its sidecar YAML into a Model
# and reports every problem with the file and element at fault.
add_library(hrik_loader
  loader/model_loader.cpp
  loader/urdf_reader.cpp
  loader/sidecar_reader.cpp
  loader/solver_config.cpp
  loader/text_file.cpp
)
target_include_directories(hrik_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/loader)
target_link_libraries(hrik_loader PUBLIC hrik_core PRIVATE PkgConfig::URDFDOM yaml-cpp)
