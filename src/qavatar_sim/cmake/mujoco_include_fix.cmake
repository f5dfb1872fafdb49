# Debian's libmujoco-dev 2.2.2 lists /usr/include/libqhull_r/ in mujoco::mujoco's include
# directories without shipping it, and CMake refuses imported targets with non-existent
# include paths. Keep only the existing ones. Used by this package and by its installed
# config, so every package that links qavatar_sim::sim gets the same fix.
if(TARGET mujoco::mujoco)
  get_target_property(_qavatar_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_qavatar_mujoco_existing)
  foreach(_dir ${_qavatar_mujoco_includes})
    if(EXISTS "${_dir}")
      list(APPEND _qavatar_mujoco_existing "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_qavatar_mujoco_existing}")
endif()
