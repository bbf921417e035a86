# server/util: what every layer above the sim shares and that knows none of them: the
# log, text formatting and escaping, writing a file safely, a non-blocking line writer, the
# stop request (signals and a deadline), a JSON writer, a rate limiter, a bounded queue.
# The standard library and POSIX only.
add_library(curtain_util STATIC
  src/format.cpp
  src/line_writer.cpp
  src/logger.cpp
  src/printable.cpp
  src/safe_write.cpp
  src/signals.cpp
)
target_include_directories(curtain_util PUBLIC include)
target_link_libraries(curtain_util PUBLIC Threads::Threads)
target_compile_features(curtain_util PUBLIC cxx_std_20)
curtain_warnings(curtain_util)
