# hrik_core: model, kinematics, closed forms, criteria and the solvers.
# Header templates (usable with ceres::Jet) plus the compiled solvers. No I/O,
# no threads, no allocation after the model is built.
add_library(hrik_core
  src/model/model.cpp
  src/model/validity.cpp
  src/model/reach_bound.cpp
  src/srs/geometry.cpp
  src/srs/analysis.cpp
  src/srs/arm_rates.cpp
  src/srs/arm_search.cpp
  src/srs/arm_continuation.cpp
  src/srs/arm_acquisition.cpp
  src/solve/arm_ik.cpp
  src/solve/limit_room.cpp
  src/solve/whole_body/problem.cpp
  src/solve/whole_body/evaluation.cpp
  src/solve/whole_body/arm_angle_arcs.cpp
  src/solve/whole_body/implicit_jacobian.cpp
  src/solve/whole_body/difference_jacobian.cpp
  src/solve/whole_body/restarts.cpp
  src/solve/whole_body/torso_feasibility.cpp
  src/solve/whole_body/limit_restoration.cpp
  src/solve/whole_body/continuation.cpp
  src/solve/whole_body/acquisition.cpp
  src/solve/whole_body/solver.cpp
  src/solve/solver.cpp
  src/solve/nonlinear_problem.cpp
  src/solve/nonlinear_solver.cpp
  src/plan/arm_path_planner.cpp
  src/plan/path_retiming.cpp
  src/plan/whole_body_path_planner.cpp
)
add_library(hrik::core ALIAS hrik_core)
set_target_properties(hrik_core PROPERTIES EXPORT_NAME core)
target_include_directories(hrik_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Ceres REQUIRED)  # header-only parts: TinySolver and Jets
target_link_libraries(hrik_core PUBLIC Eigen3::Eigen Ceres::ceres)
# Eigen and TinySolver are most of every translation unit's compile time:
# parsed once (the build from scratch is most of CI's time).
target_precompile_headers(hrik_core PRIVATE <Eigen/Core> <Eigen/Geometry> <ceres/jet.h> <ceres/tiny_solver.h>
                          <algorithm> <array> <cmath>)
# This file sets an Eigen product threshold before its first Eigen include.
set_source_files_properties(src/solve/whole_body/solver.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

# hrik_loader: start-up only. Reads a URDF plus its sidecar YAML into a Model
# and reports every problem with the file and element at fault.
add_library(hrik_loader
  loader/src/model_loader.cpp
  loader/src/urdf_reader.cpp
  loader/src/sidecar_reader.cpp
  loader/src/solver_config.cpp
  loader/src/yaml_reader.cpp
  loader/src/text_file.cpp
)
# Users include "hrik/loader/...": the readers under loader/src stay private.
add_library(hrik::loader ALIAS hrik_loader)
set_target_properties(hrik_loader PROPERTIES EXPORT_NAME loader)
target_include_directories(hrik_loader PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/loader/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hrik_loader PUBLIC hrik_core PRIVATE PkgConfig::URDFDOM yaml-cpp)
