# What the tool mains share: the option parser, the pose-line parser, the
# guard that keeps exceptions inside main, where the shipped models are; the
# options files pass the loader's start-up file checks.
add_library(hrik_tools_common options.cpp pose_line.cpp model_dir.cpp)
target_include_directories(hrik_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hrik_tools_common PUBLIC hrik_core PRIVATE hrik_loader)  # the options file's checks
file(RELATIVE_PATH models_from_bindir /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${HRIK_INSTALL_MODELDIR})
target_compile_definitions(hrik_tools_common PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}"
                           HRIK_MODELS_FROM_BINDIR="${models_from_bindir}")
