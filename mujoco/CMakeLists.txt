# The MuJoCo model of the chain (libmujoco 2.2.2, Debian libmujoco-dev). Never links
# analytic/ or odesim/ (the models stay apart). Only this folder is on the include path
# (never the project root: <mujoco/mujoco.h> must be the library's).
find_package(mujoco CONFIG REQUIRED)
# Debian's 2.2.2 config names /usr/include/libqhull_r/ (a build-time path, absent unless
# libqhull-dev is installed) as an include directory: keep only the paths that exist.
get_target_property(sx_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(sx_mujoco_existing)
foreach(dir IN LISTS sx_mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND sx_mujoco_existing "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${sx_mujoco_existing}")

add_library(sx_mujoco STATIC options.c library.c run.c summary.c linkage_model.c linkage_assembly.c linkage_loads.c linkage_frame.c
            linkage_run.c)
sx_library_headers(sx_mujoco mujocosim.h)
target_link_libraries(sx_mujoco PUBLIC sx_mechanism PRIVATE mujoco::mujoco PkgConfig::CJSON
                      ${MATH_LIBRARY})
