# The Python module `hrik` (docs/python.md), built against Debian's pybind11
# and Python 3; tests/python/ are its pytest tests.
pybind11_add_module(hrik_python hrik_module.cpp)
set_target_properties(hrik_python PROPERTIES OUTPUT_NAME hrik LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hrik_python PRIVATE hrik_loader hrik_core)
target_include_directories(hrik_python PRIVATE ${PROJECT_SOURCE_DIR}/tools/common)  # parallel_for.h
set(HRIK_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
# `pip install .` (pyproject.toml, scikit-build-core) installs the module alone:
# component python, into the wheel's root.
if(SKBUILD)
  install(TARGETS hrik_python LIBRARY DESTINATION . COMPONENT python)
endif()
