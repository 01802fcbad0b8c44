# dodge_security: the fleet's DDS Security material (fleet_security.hpp): writes the CA, the
# identities and the signed governance and permissions (`dodge security init`), and checks one
# identity's files before a daemon joins. OpenSSL only; no DDS headers.
find_package(OpenSSL 3 REQUIRED)
add_library(dodge_security src/fleet_security.cpp)
add_library(dodge::security ALIAS dodge_security)
target_include_directories(dodge_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# dodge::msgs for the topic names the permissions grant.
target_link_libraries(dodge_security PUBLIC dodge::core PRIVATE dodge::msgs OpenSSL::Crypto)
dodge_set_warnings(dodge_security)
