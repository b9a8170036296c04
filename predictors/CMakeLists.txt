add_library(kbc_predictors src/rls.cpp src/self_tuning.cpp src/self_tuning_bias.cpp src/self_tuning_trust.cpp src/oracle.cpp)
add_library(kbc::predictors ALIAS kbc_predictors)
target_include_directories(kbc_predictors PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kbc_predictors PUBLIC kbc_engine Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:kbc_warnings>)
set_target_properties(kbc_predictors PROPERTIES EXPORT_NAME predictors)
