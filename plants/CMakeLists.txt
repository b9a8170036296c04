find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Odeint integrates the two-link arm

add_library(kbc_plants src/arx_servo.cpp src/two_link_arm.cpp)
add_library(kbc::plants ALIAS kbc_plants)
target_include_directories(kbc_plants PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen appears in the public headers (fixed-size q, H); odeint only in the sources.
target_link_libraries(kbc_plants PUBLIC kbc_engine Eigen3::Eigen PRIVATE Boost::headers kbc_warnings)

