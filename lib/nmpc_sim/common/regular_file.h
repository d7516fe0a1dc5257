#pragma once
// Reading an input file that the user named (a scenario, a reference or guess
// table) without trusting what it is.
//
// Only a regular file is read. A FIFO blocks until a writer appears (possibly
// never), a character device such as /dev/zero or /dev/urandom never ends,
// /dev/stdin waits for the terminal, and a directory has no contents to read:
// each is refused from its metadata, before one byte is read. The file is
// opened with O_NONBLOCK, so that even a FIFO swapped in after the check cannot
// block the open, and the opened descriptor is checked again (fstat). At most
// `max_bytes` are read: a larger file is refused instead of being loaded.

#include <cstddef>
#include <string>

namespace nmpc {

/// What `path` is, in words, for messages: "a regular file", "a directory",
/// "a FIFO (named pipe)", "a character device", "a block device", "a socket",
/// or "missing" when it cannot be inspected.
std::string DescribeFileType(const std::string& path);

/// The whole contents of the regular file `path`, of at most `max_bytes`.
/// Throws std::runtime_error("<path>: <reason>") when the file is missing or
/// unreadable, is not a regular file, or is larger than `max_bytes`.
std::string ReadRegularFile(const std::string& path, std::size_t max_bytes);

}  // namespace nmpc
