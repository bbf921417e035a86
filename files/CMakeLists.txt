# files/: writing a file so that nothing else is lost on the way (a temporary made with
# O_EXCL | O_NOFOLLOW in the target's directory, renamed over it), and telling whether two
# paths name one file. Every file curtain writes whole goes through write_file.
add_library(curtain_files STATIC safe_write.cpp)
target_include_directories(curtain_files PUBLIC ${PROJECT_SOURCE_DIR})
curtain_warnings(curtain_files)
