# The nanobind extension `undergrowth._core`. Built by scikit-build-core (pip install .).
if(NOT DEFINED SKBUILD)
  message(STATUS "undergrowth: building the Python extension outside pip; "
                 "`pip install .` is the supported way to get the Python package.")
endif()

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_core NB_STATIC core_ext.cpp)
target_link_libraries(_core PRIVATE undergrowth_scan undergrowth_pipeline undergrowth_plan)
target_compile_definitions(_core PRIVATE UNDERGROWTH_VERSION="${PROJECT_VERSION}")
install(TARGETS _core LIBRARY DESTINATION undergrowth COMPONENT python)

# The simulator's extension `undergrowth._sim`: the ray caster, beside the core, not in it.
if(TARGET undergrowth_sim)
  nanobind_add_module(_sim NB_STATIC sim_ext.cpp)
  target_link_libraries(_sim PRIVATE undergrowth_sim)
  install(TARGETS _sim LIBRARY DESTINATION undergrowth COMPONENT python)
endif()
