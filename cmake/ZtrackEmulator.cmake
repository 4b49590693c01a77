# ztrack_target_runner(<var> <target>): sets <var> to a command path that runs the
# executable <target> on the build machine, for tests that start a built program from
# a script (cmake -P, Python). Native builds: the executable itself. Cross builds with
# CMAKE_CROSSCOMPILING_EMULATOR (aarch64 under qemu-user): a generated wrapper script
# run-<target>.sh in the current binary directory that execs the emulator on it.
include_guard(GLOBAL)

function(ztrack_target_runner var target)
  if(NOT CMAKE_CROSSCOMPILING_EMULATOR)
    set(${var} "$<TARGET_FILE:${target}>" PARENT_SCOPE)
    return()
  endif()
  set(emu "")
  foreach(arg IN LISTS CMAKE_CROSSCOMPILING_EMULATOR)
    string(APPEND emu " \"${arg}\"")
  endforeach()
  set(wrapper "${CMAKE_CURRENT_BINARY_DIR}/run-${target}.sh")
  file(GENERATE OUTPUT "${wrapper}"
    CONTENT "#!/bin/sh\n# Runs ${target} through the cross-compiling emulator.\nexec${emu} \"$<TARGET_FILE:${target}>\" \"$@\"\n"
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set(${var} "${wrapper}" PARENT_SCOPE)
endfunction()
