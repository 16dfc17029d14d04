# delam_set_target_options(<target>): C++20, the project's warning set and, with
# -DDELAM_SANITIZE=ON, AddressSanitizer + UndefinedBehaviorSanitizer (every delam target calls
# this, so the whole build is instrumented; the link flags propagate to whatever links it).
function(delam_set_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor)
  if(DELAM_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(DELAM_SANITIZE)
    # UBSan findings abort (a test fails) instead of printing and carrying on.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize-recover=undefined
                                             -fno-omit-frame-pointer -g)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()
