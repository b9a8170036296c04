find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint integrates the two-link arm

add_library(kbc_plants src/arx_servo.cpp src/two_link_arm.cpp)
add_library(kbc::plants ALIAS kbc_plants)
target_include_directories(kbc_plants PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen appears in the public headers (fixed-size q, H); odeint only in the sources.
# Boost is header-only and private, so it stays out of the exported link interface: a host needs no Boost.
target_link_libraries(kbc_plants PUBLIC kbc_engine Eigen3::Eigen
                                 PRIVATE $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:kbc_warnings>)
set_target_properties(kbc_plants PROPERTIES EXPORT_NAME plants)

# MuJoCo as an optional, independent reference plant (Debian libmujoco-dev): its own library kbc::mujoco
# (kbc_plants_mujoco), so that kbc::plants never needs MuJoCo and a host without MuJoCo can use the installed
# package. In the build tree the umbrella kbc::kbc also links it (see the top-level CMakeLists.txt), so the
# scenario layer, the CLI and the tests get MujocoArm and see KBC_HAVE_MUJOCO as before; MuJoCo itself stays
# private. Installed, it is the optional component `mujoco` (find_package(kbc CONFIG COMPONENTS mujoco)).
# KBC_HAVE_MUJOCO is also set as a CMake variable in the parent scope for the CMake code that wants it.
option(KBC_WITH_MUJOCO "Build the MuJoCo two-link arm when MuJoCo is installed" ON)
set(KBC_HAVE_MUJOCO OFF)
if(KBC_WITH_MUJOCO)
  find_package(mujoco CONFIG QUIET)
  if(mujoco_FOUND)
    set(KBC_HAVE_MUJOCO ON)
    # Debian's 2.2.2 config lists /usr/include/libqhull_r/, which exists only with libqhull-dev, and CMake
    # refuses an imported target with a missing include directory. MuJoCo's public headers never include
    # qhull, so keep just the directories that exist.
    get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
    set(mujoco_existing_includes)
    foreach(dir IN LISTS mujoco_includes)
      if(EXISTS "${dir}")
        list(APPEND mujoco_existing_includes "${dir}")
      endif()
    endforeach()
    set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")
  endif()
endif()
if(KBC_HAVE_MUJOCO)
  message(STATUS "kbc: MuJoCo ${mujoco_VERSION} found: building MujocoArm")
  add_library(kbc_plants_mujoco src/mujoco_arm.cpp)
  add_library(kbc::mujoco ALIAS kbc_plants_mujoco)
  target_link_libraries(kbc_plants_mujoco PUBLIC kbc_plants PRIVATE mujoco::mujoco $<BUILD_INTERFACE:kbc_warnings>)
  target_compile_definitions(kbc_plants_mujoco PUBLIC KBC_HAVE_MUJOCO=1)
  set_target_properties(kbc_plants_mujoco PROPERTIES EXPORT_NAME mujoco)
else()
  message(STATUS "kbc: MuJoCo not built (KBC_WITH_MUJOCO=${KBC_WITH_MUJOCO}); MujocoArm and its tests are left out")
endif()
set(KBC_HAVE_MUJOCO ${KBC_HAVE_MUJOCO} PARENT_SCOPE)
# Where the committed MJCF models live, for code that wants the default arm.
set(KBC_PLANT_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models PARENT_SCOPE)
