add_library(kbc_plants src/arx_servo.cpp)
add_library(kbc::plants ALIAS kbc_plants)
target_include_directories(kbc_plants PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kbc_plants PUBLIC kbc_engine PRIVATE kbc_warnings)
