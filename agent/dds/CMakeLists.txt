# dodge_dds: the Fast DDS adaptor (DdsNode: a Transport with a writer and a reader per topic),
# the choice of its profile file, and the one mapping between the generated IDL types and
# dodge_messages (idl_mapping.hpp). Also the daemons' timestamped log (timed_log.hpp), which
# dodge-agent and dodge-monitor both use beside the node. The only library that includes DDS
# headers; it knows nothing of planning.
add_library(dodge_dds src/dds_node.cpp)
add_library(dodge::dds ALIAS dodge_dds)
target_include_directories(dodge_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# idl_mapping.hpp includes the generated types: whoever includes it links dodge::msgs too.
# dodge::core for DdsError's base (dodge/core/error.hpp).
target_link_libraries(dodge_dds PUBLIC dodge::messages dodge::core dodge::security PRIVATE dodge::msgs)
# Where defaultLoopbackProfile() looks when the binary is not installed.
target_compile_definitions(dodge_dds PRIVATE DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dodge_set_warnings(dodge_dds)
