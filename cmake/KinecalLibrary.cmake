# kinecal_library(<name> SOURCES src/a.cc ... [PUBLIC deps...] [PRIVATE deps...]
#                 [PRIVATE_INCLUDES dirs...])
# Defines the library kinecal_<name> with the alias kinecal::<name>, the layout every kinecal
# library shares: public headers in include/kinecal/..., sources and private headers in src/,
# kinecal's warnings on its own code only. Static by default, shared with BUILD_SHARED_LIBS=ON
# (SONAME libkinecal_<name>.so.<major>). Exported as kinecal::<name> by cmake/KinecalInstall.cmake.
function(kinecal_library name)
  cmake_parse_arguments(KL "" "" "SOURCES;PUBLIC;PRIVATE;PRIVATE_INCLUDES" ${ARGN})
  add_library(kinecal_${name} ${KL_SOURCES})
  add_library(kinecal::${name} ALIAS kinecal_${name})
  set_target_properties(kinecal_${name} PROPERTIES EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(kinecal_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${KL_PRIVATE_INCLUDES})
  # The warnings are for building kinecal only: never part of an installed target's interface.
  target_link_libraries(kinecal_${name} PUBLIC ${KL_PUBLIC}
                        PRIVATE ${KL_PRIVATE} $<BUILD_INTERFACE:kinecal_warnings>)
endfunction()
