# The Python module kbc (docs/python.md): a package directory kbc/ in this build directory, so that
#   PYTHONPATH=build/<preset>/python python3 -c "import kbc"
# works after a build; `cmake --install` puts the same package into the Python site directory under the
# prefix (KBC_INSTALL_PYTHONDIR). _kbc is the compiled part; the pure-Python part (sweeps on Dask, the
# result objects) is kbc/*.py, copied beside it.
# The static libraries linked into the module (a shared object) must be position-independent code.
set(kbc_module_libraries kbc_engine kbc_plants kbc_predictors kbc_sim)
if(TARGET kbc_plants_mujoco)
  list(APPEND kbc_module_libraries kbc_plants_mujoco kbc_sim_mujoco)
endif()
set_target_properties(${kbc_module_libraries} PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_package(nlohmann_json 3.10 CONFIG REQUIRED)
set(KBC_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/kbc)

# src/bind_scenario.cpp is everything that touches the scenario layer (run, sweep, learned, explain);
# the other files bind the public C++ API (kbc::kbc) only.
pybind11_add_module(kbc_python MODULE src/module.cpp src/bind_rules.cpp src/bind_control.cpp src/bind_plants.cpp
                    src/bind_scenario.cpp src/controller_state.cpp)
set_target_properties(kbc_python PROPERTIES OUTPUT_NAME _kbc LIBRARY_OUTPUT_DIRECTORY ${KBC_PYTHON_PACKAGE_DIR})
target_link_libraries(kbc_python PRIVATE kbc::kbc kbc_sim nlohmann_json::nlohmann_json kbc_warnings)
if(TARGET kbc_plants_mujoco)
  target_link_libraries(kbc_python PRIVATE kbc_sim_mujoco)  # plant type 'mujoco', as the kbc program has it
endif()

file(GLOB KBC_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kbc/*.py)
set(copied)
foreach(source ${KBC_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${KBC_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${KBC_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${source} COMMENT "Copying python/kbc/${name}" VERBATIM)
  list(APPEND copied ${KBC_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(kbc_python_package ALL DEPENDS ${copied})
add_dependencies(kbc_python kbc_python_package)

if(KBC_INSTALL)
  set(KBC_INSTALL_PYTHONDIR ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
      CACHE STRING "Where cmake --install puts the Python package kbc, under the prefix")
  install(TARGETS kbc_python LIBRARY DESTINATION ${KBC_INSTALL_PYTHONDIR}/kbc)
  install(FILES ${KBC_PYTHON_SOURCES} DESTINATION ${KBC_INSTALL_PYTHONDIR}/kbc)
endif()

if(KBC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
