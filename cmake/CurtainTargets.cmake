# Per-target settings. Nothing here touches global flags: every target opts in.

# Warnings (and, in the sanitizer presets, ASan + UBSan or TSan) for all of our own code.
# The sanitizer builds keep line tables only (-g1): a report names every frame's file and
# line, and the build spends no time on the rest of the debug information.
function(curtain_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(CURTAIN_FUZZ)
    # ASan + UBSan, and libFuzzer's coverage in every library; only the fuzz executables
    # link its main, and the tests built beside them run as ordinary sanitized programs.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                           -fno-omit-frame-pointer -g1)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  elseif(CURTAIN_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(CURTAIN_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -g1 -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
endfunction()

# The simulation's numerics: no FMA contraction (results must not depend on the compiler's
# choice to fuse, and the AVX2, AVX-512 and Arm targets all have FMA), no errno from sqrt
# (an inline square root; the result bits are unchanged). No -ffast-math: it would allow
# reassociation, and the state hash would depend on it. No -march: the kernels choose
# their instructions at run time (server/sim/src/kernels.hpp), and a -march flag would leave
# out every target below it.
function(curtain_sim_numerics target)
  target_compile_options(${target} PRIVATE -ffp-contract=off -fno-math-errno)
endfunction()

# Code that computes what reaches the sim (input mapping and filters) but is not
# vectorised: only the no-contraction rule, so its floats match in every build type.
function(curtain_exact_float target)
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()
