# Two dependencies that need more than find_package, shared by the build (CMakeLists.txt) and the
# installed package (kinecalConfig.cmake, which installs this file beside itself).

# Debian's libmujoco-dev 2.2.2 config lists /usr/include/libqhull_r/, which the package does not
# install, and CMake refuses an imported target with a missing include directory: drop the
# include directories of mujoco::mujoco that do not exist.
function(kinecal_fix_mujoco_includes)
  get_target_property(includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(existing)
  foreach(dir IN LISTS includes)
    if(EXISTS "${dir}")
      list(APPEND existing "${dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${existing}")
endfunction()

# OSMesa (Debian libosmesa6-dev) has no CMake package: defines the imported target
# kinecal::osmesa when GL/osmesa.h and libOSMesa are found, and sets KINECAL_OSMESA_FOUND.
macro(kinecal_find_osmesa)
  find_path(KINECAL_OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_library(KINECAL_OSMESA_LIBRARY OSMesa)
  set(KINECAL_OSMESA_FOUND FALSE)
  if(KINECAL_OSMESA_INCLUDE_DIR AND KINECAL_OSMESA_LIBRARY)
    set(KINECAL_OSMESA_FOUND TRUE)
    if(NOT TARGET kinecal::osmesa)
      add_library(kinecal::osmesa UNKNOWN IMPORTED)
      set_target_properties(kinecal::osmesa PROPERTIES
        IMPORTED_LOCATION "${KINECAL_OSMESA_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${KINECAL_OSMESA_INCLUDE_DIR}")
    endif()
  endif()
endmacro()
