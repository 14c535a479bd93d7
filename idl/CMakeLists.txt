# SPDX-License-Identifier: Apache-2.0
# The wire contract. fastddsgen generates the C++ types into the build tree at build time;
# nothing generated is committed.
set(HK_IDL_FILES bounds loop state params observation)
set(HK_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${HK_IDL_GEN_DIR})

set(HK_IDL_SOURCES "")
foreach(name IN LISTS HK_IDL_FILES)
  set(outputs ${HK_IDL_GEN_DIR}/${name}.h ${HK_IDL_GEN_DIR}/${name}.cxx)
  if(NOT name STREQUAL "bounds")
    list(APPEND outputs ${HK_IDL_GEN_DIR}/${name}PubSubTypes.h ${HK_IDL_GEN_DIR}/${name}PubSubTypes.cxx)
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -replace -d ${HK_IDL_GEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl ${CMAKE_CURRENT_SOURCE_DIR}/bounds.idl
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND HK_IDL_SOURCES ${outputs})
endforeach()

add_library(hk_idl STATIC ${HK_IDL_SOURCES})
target_include_directories(hk_idl SYSTEM PUBLIC ${HK_IDL_GEN_DIR})
target_link_libraries(hk_idl PUBLIC fastrtps fastcdr)
set_target_properties(hk_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
