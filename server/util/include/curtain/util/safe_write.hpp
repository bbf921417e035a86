// Writing a whole file safely, and telling whether two paths are one file.
// docs/architecture.md, Writing files, says which files go through here and why.
#pragma once

#include <string>
#include <string_view>

namespace curtain::util {

// Where a write to `path` lands: `path` with every symbolic link on its last part
// followed (a dangling one to where it points), absolute and normalised, directories'
// links resolved. "" when `path` is empty or its links loop.
std::string write_target(const std::string& path);

// Makes `bytes` the whole content of `path`. A regular file (or a new one) is replaced
// atomically: the bytes go to a temporary created with O_CREAT | O_EXCL | O_NOFOLLOW and
// a random name in the target's directory, which is synced and renamed over the target,
// so a reader sees the old file or the new one and a link planted at a predictable
// name is never followed. A `path` that is a symbolic link is written to its target
// (write_target): the link stays a link. The target keeps its mode and, where the
// process may, its owner; a new file gets 0666 less the umask. A read-only file (no
// owner write bit, even for root) is refused. A device, FIFO or socket (/dev/stdout, a
// pipe) is written in place, never renamed over. On failure the target is as it was and
// `error` says why ("cannot write F: ...").
bool write_file(const std::string& path, std::string_view bytes, std::string& error);

// Why write_file(path, ...) would fail before writing a byte (a loop of links, a
// directory, a read-only file, a directory it cannot create a temporary in), or "": for
// a command to check an output at its start, without creating it.
std::string write_problem(const std::string& path);

// Whether writing `a` would change what `b` reads (or the other way round): the same
// device and inode when both exist (also through links and hard links), else the same
// write_target.
bool same_file(const std::string& a, const std::string& b);

}  // namespace curtain::util
