# kinecal_library(<name> SOURCES src/a.cc ... [PUBLIC deps...] [PRIVATE deps...]
#                 [PRIVATE_INCLUDES dirs...])
# Defines the library kinecal_<name> with the alias kinecal::<name>, the layout every kinecal
# library shares: public headers in include/kinecal/..., sources and private headers in src/,
# kinecal's warnings on its own code only.
function(kinecal_library name)
  cmake_parse_arguments(KL "" "" "SOURCES;PUBLIC;PRIVATE;PRIVATE_INCLUDES" ${ARGN})
  add_library(kinecal_${name} ${KL_SOURCES})
  add_library(kinecal::${name} ALIAS kinecal_${name})
  target_include_directories(kinecal_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${KL_PRIVATE_INCLUDES})
  target_link_libraries(kinecal_${name} PUBLIC ${KL_PUBLIC} PRIVATE ${KL_PRIVATE} kinecal_warnings)
endfunction()
