# dodge_messages: what the daemons exchange, as plain structs (messages.hpp mirrors
# idl/dodge.idl), the Transport they send through, and the counter of dropped messages. No DDS,
# no planning core: the protocol, the executor and the monitor's fleet view all build on it.
add_library(dodge_messages src/messages.cpp src/transport.cpp)
add_library(dodge::messages ALIAS dodge_messages)
target_include_directories(dodge_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# commitDigest uses the project's one fingerprint (core/hash.hpp).
target_link_libraries(dodge_messages PRIVATE dodge::core)
dodge_set_warnings(dodge_messages)
