# server/app: the wiring, by role. Each role is a target whose public headers are in its
# include/curtain/app/ and whose sources are in its src/:
#   monitor/   the lines `curtain monitor` prints (its own target: the monitor fuzzer uses it)
#   runtime/   what the commands share: the runtime, the hand-off from the network thread,
#              the sim controller, frontends, recording, replay, the state file, latency
#   sweep/     curtain sweep's scenes, measurements and report
#   commands/  each command's setup and the executable (headers private to it)
add_subdirectory(monitor)
add_subdirectory(runtime)
add_subdirectory(sweep)
add_subdirectory(commands)
