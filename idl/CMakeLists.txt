# dodge_msgs: C++ type support for idl/dodge.idl and idl/nav_msgs.idl, generated at build time by
# fastddsgen so the IDL stays the only definition of the wire types. Consumers include
# <dodge/msg/dodgePubSubTypes.h> and <dodge/ros/nav_msgsPubSubTypes.h> (generated) and
# <dodge/msg/topics.hpp> (topic table).
find_program(DODGE_FASTDDSGEN fastddsgen REQUIRED DOC "eProsima Fast DDS-Gen (Debian package fastddsgen)")

set(dodge_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(dodge_gen_sources)

# fastddsgen 2.3 quirks: -typeros2 makes the registered type names follow ROS 2
# ("dodge::msg::dds_::Heartbeat_"); without -replace it keeps existing files ("exists.
# Skipping.", exit 0), so an edited IDL would not take effect; it fails on a missing output
# directory; and it leaves its preprocessed copy as <temp dir>/<name>.idl.cc, /tmp by default,
# where two build trees generating at once would race, hence -t inside this build tree.
# dodge_generate(NAME DIR): idl/NAME.idl into generated/DIR/NAME{,PubSubTypes}.{h,cxx}.
function(dodge_generate name dir)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  set(out ${dodge_gen_root}/${dir})
  set(tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-tmp/${name})
  set(files ${out}/${name}.h ${out}/${name}.cxx ${out}/${name}PubSubTypes.h ${out}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out} ${tmp}
    COMMAND ${DODGE_FASTDDSGEN} -typeros2 -replace -t ${tmp} -d ${out} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen: generating type support from idl/${name}.idl"
    VERBATIM)
  set(dodge_gen_sources ${dodge_gen_sources} ${out}/${name}.cxx ${out}/${name}PubSubTypes.cxx PARENT_SCOPE)
endfunction()

# dodge's own messages, and the ROS 2 ones a route is published as (<dodge/ros/nav_msgs.h>).
dodge_generate(dodge dodge/msg)
dodge_generate(nav_msgs dodge/ros)

add_library(dodge_msgs STATIC ${dodge_gen_sources})
add_library(dodge::msgs ALIAS dodge_msgs)
# Generated code is third-party style: SYSTEM include so its headers stay quiet in our
# targets, and no dodge warnings or -Werror on it (-Wno-error also overrides a -Werror that
# comes in through CMAKE_CXX_FLAGS).
target_include_directories(dodge_msgs SYSTEM PUBLIC ${dodge_gen_root})
target_include_directories(dodge_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dodge_msgs PRIVATE -Wno-error)
target_link_libraries(dodge_msgs PUBLIC fastrtps fastcdr)
