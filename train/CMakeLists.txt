# The REINFORCE trainer. Never linked into the daemons.
add_library(dodge_train src/trainer.cpp)
add_library(dodge::train ALIAS dodge_train)
target_include_directories(dodge_train PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dodge_train PUBLIC dodge::policy)
dodge_set_warnings(dodge_train)
