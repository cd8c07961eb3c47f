#pragma once
// Internal to the loader: the sidecar YAML, i.e. what URDF cannot express.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "load_error_sink.h"

namespace hrik::loader {

struct PassiveSpec {
  std::string element;  // where it stands in the file, for error messages
  std::string joint;
  std::vector<std::pair<std::string, double>> terms;
  double offset = 0.0;
};

struct LimitTableSpec {
  std::string element;
  std::string joint, depends_on;
  std::vector<std::array<double, 3>> rows;  // x, lower, upper
};

struct ArmSpec {
  std::string element;
  std::string name;
  std::vector<std::string> joints;
  std::vector<std::string> joint_elements;
  std::string tcp;
  std::string tcp_element;  // "arms[i].tcp (line n)"
};

struct Sidecar {
  std::string name;  // optional; the URDF robot name otherwise
  std::string urdf;  // path as written in the file
  double srs_tolerance;
  std::vector<PassiveSpec> passive;
  std::vector<LimitTableSpec> limits;
  std::vector<ArmSpec> arms;
};

bool readSidecar(const std::string& path, Sidecar& out, ErrorSink& sink);

}  // namespace hrik::loader
