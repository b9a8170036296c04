find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint integrates the two-link arm

add_library(kbc_plants src/arx_servo.cpp src/two_link_arm.cpp)
add_library(kbc::plants ALIAS kbc_plants)
target_include_directories(kbc_plants PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen appears in the public headers (fixed-size q, H); odeint only in the sources.
target_link_libraries(kbc_plants PUBLIC kbc_engine Eigen3::Eigen PRIVATE Boost::headers kbc_warnings)

# MuJoCo as an optional, independent reference plant (Debian libmujoco-dev). Its sources join kbc_plants,
# so anything that links kbc::plants gets MujocoArm and sees KBC_HAVE_MUJOCO; MuJoCo itself stays private.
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
  target_sources(kbc_plants PRIVATE src/mujoco_arm.cpp)
  target_link_libraries(kbc_plants PRIVATE mujoco::mujoco)
  target_compile_definitions(kbc_plants PUBLIC KBC_HAVE_MUJOCO=1)
else()
  message(STATUS "kbc: MuJoCo not built (KBC_WITH_MUJOCO=${KBC_WITH_MUJOCO}); MujocoArm and its tests are left out")
endif()
set(KBC_HAVE_MUJOCO ${KBC_HAVE_MUJOCO} PARENT_SCOPE)
# Where the committed MJCF models live, for code that wants the default arm.
set(KBC_PLANT_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models PARENT_SCOPE)
